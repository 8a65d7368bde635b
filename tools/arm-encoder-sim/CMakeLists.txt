add_executable(arm-encoder-sim main.cpp)
target_link_libraries(arm-encoder-sim PRIVATE armcli arm)
