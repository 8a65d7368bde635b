include(GoogleTest)

# One GoogleTest binary for the library: every tests/unit/PART/*_test.cpp (ninja's x_test.cc style).
file(GLOB_RECURSE ARM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(arm_unit_tests ${ARM_UNIT_TESTS})
arm_target_warnings(arm_unit_tests)
target_link_libraries(arm_unit_tests PRIVATE arm armcli GTest::gtest GTest::gtest_main
                                             ${orocos_kdl_LIBRARIES} ${ARM_KDL_PARSER_LIBRARY})
target_include_directories(arm_unit_tests PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${ARM_KDL_PARSER_INCLUDE_DIR}
                                                  ${CMAKE_SOURCE_DIR}/lib/src
                                                  ${CMAKE_CURRENT_SOURCE_DIR}/vectors
                                                  ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_compile_definitions(arm_unit_tests PRIVATE ARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                   ARM_CHECK_URDF="${ARM_CHECK_URDF}")
gtest_discover_tests(arm_unit_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "ARM_SRC=${CMAKE_SOURCE_DIR}")

# CLI tests run the real binaries: every tests/cli/*_test.sh is one CTest test.
file(GLOB ARM_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.sh)
foreach(script ${ARM_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script})
  set_tests_properties(cli.${name} PROPERTIES
    ENVIRONMENT "ARM_BIN=${CMAKE_BINARY_DIR}/bin;ARM_SRC=${CMAKE_SOURCE_DIR};ARMKIT_MODEL="
    TIMEOUT 300)
endforeach()

# The hostile-input table once more, against a sanitized build of the tools (scripts/test builds
# one into build-hostile/ and names its bin/ here): undefined behaviour on a hostile number fails.
set(ARM_HOSTILE_BIN "" CACHE PATH "bin/ of a sanitized build of the tools for cli.hostile_inputs_sanitized")
if(ARM_HOSTILE_BIN)
  add_test(NAME cli.hostile_inputs_sanitized COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_inputs_test.sh)
  set_tests_properties(cli.hostile_inputs_sanitized PROPERTIES
    ENVIRONMENT "ARM_BIN=${ARM_HOSTILE_BIN};ARM_SRC=${CMAKE_SOURCE_DIR}"
    TIMEOUT 300)
endif()

# The project stands on its own: no tracked file points outside the repository, and every
# docs page a file names exists (tests/arch/self_contained_test.sh).
add_test(NAME arch.self_contained COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/arch/self_contained_test.sh)
set_tests_properties(arch.self_contained PROPERTIES
  ENVIRONMENT "ARM_SRC=${CMAKE_SOURCE_DIR}"
  TIMEOUT 60)

# DynamixelSDK as the client of the simulator (scripts/sdk-check), when the SDK is given.
if(TARGET arm_dynamixel_sdk)
  add_subdirectory(sdk)
endif()

# Fuzz corpus replay: tests/fuzz/CMakeLists.txt builds the fuzz targets' replay drivers.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

# Architecture checks: the layering of the library's parts, and the length of its functions.
foreach(name layers function_length)
  add_test(NAME arch.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/arch/${name}_test.sh)
  set_tests_properties(arch.${name} PROPERTIES ENVIRONMENT "ARM_SRC=${CMAKE_SOURCE_DIR}")
endforeach()

# The servo registry (data/servos/README.md): every model file checked against the format, against
# the other files and against facts read by hand from the e-manual; and the checker shown catching
# each kind of planted fault.
add_test(NAME servos.registry COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/servos/check_registry.py ${CMAKE_SOURCE_DIR}/data/servos)
add_test(NAME servos.registry_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/servos/check_registry_test.sh)
# About 35 validator runs, one per planted fault: some 10 s of CPU, but a minute of wall time on a
# loaded 2-core machine (measured 59 s at load 11.5), so the timeout guards a hang, not the load.
set_tests_properties(servos.registry_selftest PROPERTIES
  ENVIRONMENT "ARM_SRC=${CMAKE_SOURCE_DIR}"
  TIMEOUT 240)
