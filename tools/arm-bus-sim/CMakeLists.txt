add_executable(arm-bus-sim main.cpp)
target_link_libraries(arm-bus-sim PRIVATE armcli arm)
