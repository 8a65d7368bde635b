# ROBOTIS DynamixelSDK (Apache-2.0) as the peer client of the simulated Protocol 2.0 bus: the
# fidelity check (tests/sdk, scripts/sdk-check) and the SDK half of the control-loop bench
# (bench/control_loop_bench.cpp). Its code never enters this repository: it is compiled from the
# directory given at configure time, its c++/ folder, e.g.
#   cmake -S . -B build-sdk -DARM_DYNAMIXEL_SDK_DIR=/path/to/DynamixelSDK/c++
# Without it, both are left out (the bench's SDK rows say so) and nothing in CTest needs it.
set(ARM_DYNAMIXEL_SDK_DIR "" CACHE PATH "DynamixelSDK's c++/ directory, for scripts/sdk-check and the control-loop bench's peer (empty: skipped)")

if(NOT ARM_DYNAMIXEL_SDK_DIR)
  message(STATUS "DynamixelSDK: not given (-DARM_DYNAMIXEL_SDK_DIR=/path/to/DynamixelSDK/c++): "
                 "the SDK fidelity check and the SDK rows of control_loop_bench are skipped")
  return()
endif()
set(_sdk ${ARM_DYNAMIXEL_SDK_DIR})
if(NOT EXISTS ${_sdk}/include/dynamixel_sdk/dynamixel_sdk.h OR NOT EXISTS ${_sdk}/src/dynamixel_sdk/protocol2_packet_handler.cpp)
  message(FATAL_ERROR "ARM_DYNAMIXEL_SDK_DIR=${_sdk} is not DynamixelSDK's c++/ directory "
                      "(no include/dynamixel_sdk/dynamixel_sdk.h or src/dynamixel_sdk/protocol2_packet_handler.cpp)")
endif()

# The SDK's own list of portable sources plus its Linux port handler (its c++/CMakeLists.txt also
# builds the "easy SDK", which neither user here needs). Built as a static library with the
# build type's flags, so that the bench compares like with like; its warnings are not ours.
add_library(arm_dynamixel_sdk STATIC
  ${_sdk}/src/dynamixel_sdk/group_bulk_read.cpp
  ${_sdk}/src/dynamixel_sdk/group_bulk_write.cpp
  ${_sdk}/src/dynamixel_sdk/group_sync_read.cpp
  ${_sdk}/src/dynamixel_sdk/group_sync_write.cpp
  ${_sdk}/src/dynamixel_sdk/group_fast_bulk_read.cpp
  ${_sdk}/src/dynamixel_sdk/group_fast_sync_read.cpp
  ${_sdk}/src/dynamixel_sdk/group_handler.cpp
  ${_sdk}/src/dynamixel_sdk/packet_handler.cpp
  ${_sdk}/src/dynamixel_sdk/port_handler.cpp
  ${_sdk}/src/dynamixel_sdk/port_handler_linux.cpp
  ${_sdk}/src/dynamixel_sdk/protocol1_packet_handler.cpp
  ${_sdk}/src/dynamixel_sdk/protocol2_packet_handler.cpp)
target_include_directories(arm_dynamixel_sdk SYSTEM PUBLIC ${_sdk}/include/dynamixel_sdk)
target_compile_options(arm_dynamixel_sdk PRIVATE -w)
target_compile_definitions(arm_dynamixel_sdk PUBLIC ARM_HAVE_DYNAMIXEL_SDK=1)
message(STATUS "DynamixelSDK: ${_sdk}")
