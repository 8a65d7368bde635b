add_executable(arm-traj main.cpp)
target_link_libraries(arm-traj PRIVATE armcli arm)
