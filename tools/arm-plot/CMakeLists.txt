add_executable(arm-plot main.cpp)
target_link_libraries(arm-plot PRIVATE armcli arm)
