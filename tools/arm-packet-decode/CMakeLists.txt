add_executable(arm-packet-decode main.cpp)
target_link_libraries(arm-packet-decode PRIVATE armcli arm)
