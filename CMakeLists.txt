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

add_compile_options(-Wall -Wextra -Wpedantic)
if(ARM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(ArmDependencies)

add_subdirectory(lib)
add_subdirectory(tools)
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/CMakeLists.txt)
  add_subdirectory(firmware)
endif()
# The DC-arm simulator in the library runs the firmware's portable core compiled for the host.
if(TARGET armfw_core)
  target_link_libraries(arm PUBLIC armfw_core)
endif()
if(ARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
