add_executable(arm-ik main.cpp)
target_link_libraries(arm-ik PRIVATE armcli arm)
