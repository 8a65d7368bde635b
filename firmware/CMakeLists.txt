# Firmware of the DC-Robot Arm's joint controllers (docs/firmware.md).
# - armfw_core: the portable C99 core built for the host (the simulator and the host tests link it),
#   plus the host-only drive-train model fw_motor.c.
# - firmware: the PIC18F4520 images (one .hex per controller ID) built with SDCC's pic16 port from
#   scripts/pic-toolchain, and their gpsim tests. Without the toolchain these tests FAIL: nothing
#   is skipped in silence.

add_library(armfw_core STATIC
  core/dc_proto.c core/fw_ring.c core/fw_joint.c core/fw_table.c core/fw_motor.c)
target_include_directories(armfw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(armfw_core PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                            POSITION_INDEPENDENT_CODE ON)
find_library(ARMFW_LIBM m)
if(ARMFW_LIBM)
  target_link_libraries(armfw_core PUBLIC ${ARMFW_LIBM})
endif()
add_library(armfw::core ALIAS armfw_core)

# The main loop over hal.h, for tests that supply a fake HAL (the chip links it with its port).
add_library(armfw_app STATIC core/fw_app.c)
target_link_libraries(armfw_app PUBLIC armfw_core)
set_target_properties(armfw_app PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

set(ARMFW_TEST_DIR ${CMAKE_SOURCE_DIR}/tests/firmware)

if(ARM_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  file(GLOB ARMFW_HOST_TESTS CONFIGURE_DEPENDS ${ARMFW_TEST_DIR}/*_test.cpp)
  add_executable(armfw_host_tests ${ARMFW_HOST_TESTS} ${ARMFW_TEST_DIR}/fake_hal.cpp)
  target_link_libraries(armfw_host_tests PRIVATE armfw_app armfw_core GTest::gtest GTest::gtest_main)
  target_include_directories(armfw_host_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/vectors)
  target_compile_definitions(armfw_host_tests PRIVATE
    ARMFW_VECTORS="${CMAKE_SOURCE_DIR}/tests/vectors/dc-protocol.txt")
  gtest_discover_tests(armfw_host_tests TEST_PREFIX "firmware.host." DISCOVERY_TIMEOUT 60)
endif()

if(NOT ARM_BUILD_FIRMWARE)
  return()
endif()

# The toolchain: -DARM_PIC_TOOLCHAIN=PREFIX (what scripts/pic-toolchain prints), else the cache
# scripts/pic-toolchain fills by default.
set(ARM_PIC_TOOLCHAIN "" CACHE PATH "SDCC pic16 prefix built by scripts/pic-toolchain")
set(_armfw_tc "${ARM_PIC_TOOLCHAIN}")
if(NOT _armfw_tc)
  file(GLOB _armfw_found /var/cache/armkit/sdcc-pic16-* $ENV{HOME}/.cache/armkit/sdcc-pic16-*)
  foreach(d ${_armfw_found})
    if(EXISTS ${d}/.armkit-complete)
      set(_armfw_tc ${d})
    endif()
  endforeach()
endif()
find_program(ARMFW_GPSIM gpsim)
find_package(Python3 COMPONENTS Interpreter)

set(_armfw_missing "")
if(NOT _armfw_tc OR NOT EXISTS "${_armfw_tc}/bin/sdcc" OR NOT EXISTS "${_armfw_tc}/armkit-device/libdev18f4520.lib")
  set(_armfw_missing "SDCC pic16 toolchain not found (ARM_PIC_TOOLCHAIN='${ARM_PIC_TOOLCHAIN}'); run scripts/pic-toolchain and pass -DARM_PIC_TOOLCHAIN=<the prefix it prints>")
elseif(NOT ARMFW_GPSIM)
  set(_armfw_missing "gpsim not found (apt-get install gpsim)")
elseif(NOT Python3_Interpreter_FOUND)
  set(_armfw_missing "python3 not found (the gpsim harness needs it)")
endif()

if(_armfw_missing)
  message(WARNING "firmware: ${_armfw_missing}. The firmware tests will FAIL.")
  if(ARM_BUILD_TESTS)
    add_test(NAME firmware.toolchain
             COMMAND ${CMAKE_COMMAND} -E echo "firmware: ${_armfw_missing}")
    # Echo exits 0; make the test fail on its own output so a missing toolchain is never a pass.
    set_tests_properties(firmware.toolchain PROPERTIES FAIL_REGULAR_EXPRESSION "firmware:")
  endif()
  return()
endif()

set(ARMFW_OUT ${CMAKE_BINARY_DIR}/firmware)
set(ARMFW_IDS 1 2 3 4 5 6 7 8 9 10 11 12)
set(ARMFW_HEX "")
set(ARMFW_HEX_ONLY "")
foreach(id ${ARMFW_IDS})
  list(APPEND ARMFW_HEX ${ARMFW_OUT}/joint${id}.hex ${ARMFW_OUT}/joint${id}.cod)
  list(APPEND ARMFW_HEX_ONLY ${ARMFW_OUT}/joint${id}.hex)
endforeach()
file(GLOB ARMFW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.[ch]
     ${CMAKE_CURRENT_SOURCE_DIR}/port/pic18f4520/*.[ch] ${CMAKE_CURRENT_SOURCE_DIR}/hal.h)
add_custom_command(
  OUTPUT ${ARMFW_HEX} ${ARMFW_OUT}/size.txt
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/build-firmware --toolchain ${_armfw_tc} --out ${ARMFW_OUT}
  DEPENDS ${ARMFW_SOURCES} ${CMAKE_SOURCE_DIR}/scripts/build-firmware ${ARMFW_TEST_DIR}/fw_size.py
  COMMENT "SDCC pic16: PIC18F4520 joint-controller images (flash/RAM use follows)"
  VERBATIM)
add_custom_target(firmware ALL DEPENDS ${ARMFW_HEX})

if(ARM_BUILD_TESTS)
  # Each gpsim scenario is one CTest test; the harness fails on every gpsim failure mode.
  foreach(t uart-read uart-write-reply bad-checksum arm-packet counter-read counter-wrap counter-ccw
            write-drive write-goal-stop pwm-frequency isr-timing burst-joint burst-arm line-budget line-mix
            de-pin rx-overrun watchdog)
    add_test(NAME firmware.gpsim.${t}
             COMMAND ${Python3_EXECUTABLE} ${ARMFW_TEST_DIR}/gpsim_test.py
                     --gpsim ${ARMFW_GPSIM} --firmware ${ARMFW_OUT} --work ${CMAKE_CURRENT_BINARY_DIR}/gpsim/${t}
                     --vectors ${CMAKE_SOURCE_DIR}/tests/vectors/dc-protocol.txt ${t})
    set_tests_properties(firmware.gpsim.${t} PROPERTIES TIMEOUT 600)
  endforeach()
  # Watchdog, brown-out reset and the other configuration words, read from every image.
  add_test(NAME firmware.config-bits COMMAND ${Python3_EXECUTABLE} ${ARMFW_TEST_DIR}/config_bits.py ${ARMFW_HEX_ONLY})
  # Each gpsim scenario fails on the fault it names (builds its own mutant images; 2 at a time).
  add_test(NAME firmware.mutants
           COMMAND ${Python3_EXECUTABLE} ${ARMFW_TEST_DIR}/mutants.py --toolchain ${_armfw_tc} --gpsim ${ARMFW_GPSIM}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/mutants --vectors ${CMAKE_SOURCE_DIR}/tests/vectors/dc-protocol.txt)
  set_tests_properties(firmware.mutants PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
