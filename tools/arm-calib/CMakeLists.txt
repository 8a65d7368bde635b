add_executable(arm-calib main.cpp)
target_link_libraries(arm-calib PRIVATE armcli arm)
