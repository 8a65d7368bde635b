cmake_minimum_required(VERSION 3.25)
project(armkit VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Drive and debug robot arms over serial packet links")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The tools are benchmarked by records per second: an unoptimised default would mislead.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ARM_BUILD_TESTS "Build the unit and CLI tests" ON)
option(ARM_BUILD_BENCH "Build the Google Benchmark programs in bench/" OFF)
option(ARM_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(ARM_BUILD_FIRMWARE "Build the PIC18F4520 firmware and its gpsim tests (needs scripts/pic-toolchain)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

# Warnings are set per target (arm_target_warnings), so that third-party code built here is not
# held to them; CI builds with -Werror (ARM_WERROR, on when the environment says CI=true).
if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
  set(_arm_werror_default ON)
else()
  set(_arm_werror_default OFF)
endif()
option(ARM_WERROR "Treat compiler warnings as errors" ${_arm_werror_default})
function(arm_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(ARM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
# float-cast-overflow is named apart: GCC's "undefined" leaves it out (clang's includes it), and
# a double converted to an integer it does not fit is the undefined behaviour hostile numbers
# cause (docs/cli.md "Numbers"). Any report stops the program, so a test sees it as a failure.
set(ARM_SANITIZERS address,undefined,float-cast-overflow)
if(ARM_SANITIZE)
  add_compile_options(-fsanitize=${ARM_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ARM_SANITIZERS})
endif()

include(ArmDependencies)
include(ArmDynamixelSdk)
include(GNUInstallDirs)

# The firmware first: the library's DC-arm simulator links its portable core (armfw_core).
add_subdirectory(firmware)
foreach(target armfw_core armfw_app armfw_host_tests)
  if(TARGET ${target})
    arm_target_warnings(${target})
  endif()
endforeach()
add_subdirectory(lib)
add_subdirectory(tools)
# cmake --install: the tools and their man pages (tools/CMakeLists.txt), the protocols' page and
# the model and calibration files a user starts an arm of their own from.
install(FILES man/armkit-protocols.7 DESTINATION ${CMAKE_INSTALL_MANDIR}/man7)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/armkit)
if(ARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
