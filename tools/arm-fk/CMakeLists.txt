add_executable(arm-fk main.cpp)
target_link_libraries(arm-fk PRIVATE armcli arm)
