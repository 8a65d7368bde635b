add_executable(arm-grasp main.cpp plan_text.cpp)
target_link_libraries(arm-grasp PRIVATE armcli arm)
