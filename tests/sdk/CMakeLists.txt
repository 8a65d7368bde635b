# The fidelity check with DynamixelSDK as the client (sdk_check.cpp), built only when the SDK's
# directory is given (cmake/ArmDynamixelSdk.cmake); scripts/sdk-check runs it against arm-bus-sim.
# Not a CTest test: the CI machine has no SDK.
add_executable(arm_sdk_check sdk_check.cpp)
arm_target_warnings(arm_sdk_check)
target_link_libraries(arm_sdk_check PRIVATE arm_dynamixel_sdk)
