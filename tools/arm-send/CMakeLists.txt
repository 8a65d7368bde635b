add_executable(arm-send main.cpp)
target_link_libraries(arm-send PRIVATE armcli arm)
