# Google Benchmark programs: every bench/*_bench.cpp is one executable, with its peers (KDL) in
# the same run. Built with -DARM_BUILD_BENCH=ON (scripts/bench does that).
file(GLOB ARM_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${ARM_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  arm_target_warnings(${name})
  target_link_libraries(${name} PRIVATE arm armcli benchmark::benchmark ${orocos_kdl_LIBRARIES})
  target_include_directories(${name} PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${CMAKE_SOURCE_DIR}/lib/src)
endforeach()
# The benches that start arm-bus-sim find it beside themselves.
add_dependencies(bus_bench arm-bus-sim)
add_dependencies(control_loop_bench arm-bus-sim)
# The control loop's peer, DynamixelSDK, when its directory is given (cmake/ArmDynamixelSdk.cmake);
# without it the bench reports its SDK half skipped.
if(TARGET arm_dynamixel_sdk)
  target_link_libraries(control_loop_bench PRIVATE arm_dynamixel_sdk)
endif()
