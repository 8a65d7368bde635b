add_executable(arm-packet-encode main.cpp)
target_link_libraries(arm-packet-encode PRIVATE armcli arm)
