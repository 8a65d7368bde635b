# The library, one static library per part (docs/architecture.md). Each part is a folder of the
# same name under include/arm/ and src/, and links only the parts it may use: its DEPS here are
# the one statement of the allowed dependencies, read by the layering check too
# (tests/arch/check_layers.py), which also holds each part's headers to them.
#
#   arm_part(NAME [DEPS part...] [LIBS target...] [PRIVATE_LIBS target...] [NO_IO] [NO_PORTS])
#
# NO_IO: the part does no I/O at all (no file, terminal or port header); NO_PORTS: no port or
# terminal header (files are fine). The layering check enforces both flags.
set(ARM_PARTS "" CACHE INTERNAL "")
function(arm_part name)
  cmake_parse_arguments(P "NO_IO;NO_PORTS" "" "DEPS;LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  set(target arm_${name})
  if(sources)
    add_library(${target} STATIC ${sources})
    set(scope PUBLIC)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    arm_target_warnings(${target})
    if(ARM_BUILD_FUZZERS)
      target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)  # coverage feedback
    endif()
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(arm::${name} ALIAS ${target})
  target_include_directories(${target} ${scope} ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_features(${target} ${scope} cxx_std_20)
  foreach(dep ${P_DEPS})
    target_link_libraries(${target} ${scope} arm_${dep})
  endforeach()
  target_link_libraries(${target} ${scope} ${P_LIBS})
  if(P_PRIVATE_LIBS)
    target_link_libraries(${target} PRIVATE ${P_PRIVATE_LIBS})
  endif()
  set(ARM_PARTS ${ARM_PARTS} ${name} CACHE INTERNAL "")
endfunction()

arm_part(base NO_IO)
arm_part(records DEPS base NO_PORTS)
arm_part(model DEPS base registry LIBS Eigen3::Eigen fmt::fmt PRIVATE_LIBS tomlplusplus::tomlplusplus NO_PORTS)
arm_part(kinematics DEPS base model NO_IO)
arm_part(protocol DEPS base model records registry NO_IO)
arm_part(registry DEPS base records PRIVATE_LIBS tomlplusplus::tomlplusplus NO_PORTS)  # toml++ parses the built-in text
arm_part(transport DEPS base model protocol registry PRIVATE_LIBS PkgConfig::LIBSERIALPORT)
arm_part(sim DEPS base model protocol registry PRIVATE_LIBS armfw_core NO_IO)
arm_part(monitor DEPS base model protocol registry transport NO_IO)
arm_part(simhost DEPS base model protocol transport sim PRIVATE_LIBS Threads::Threads)
arm_part(connect DEPS base model transport simhost NO_IO)
arm_part(planning DEPS base model kinematics NO_IO)
arm_part(plot DEPS base model kinematics planning NO_IO)
arm_part(urdf DEPS base model kinematics PRIVATE_LIBS urdfdom::urdfdom_model NO_IO)  # urdfdom parses the text
# The registry's data files, compiled in as text (lib/src/registry/embedded_files.hpp).
file(GLOB ARM_SERVO_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/servos/*.toml)
set(ARM_SERVO_FILES_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/servo_files.cpp)
add_custom_command(OUTPUT ${ARM_SERVO_FILES_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_SOURCE_DIR}/data/servos -DOUT=${ARM_SERVO_FILES_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/EmbedServoFiles.cmake
  DEPENDS ${ARM_SERVO_FILES} ${CMAKE_SOURCE_DIR}/cmake/EmbedServoFiles.cmake
  COMMENT "Building the servo registry's files in")
target_sources(arm_registry PRIVATE ${ARM_SERVO_FILES_CPP})

# The RX-64's register addresses, ranges and unit factors as compile-time constants, generated
# from its registry file (lib/include/arm/protocol/control_table.hpp includes them).
include(${CMAKE_SOURCE_DIR}/cmake/Rx64Registers.cmake)
arm_rx64_registers(${CMAKE_SOURCE_DIR}/data/servos/RX-64.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/generated/include/arm/protocol/rx64_registers.hpp)
target_include_directories(arm_protocol PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated/include)

# The DC arm's simulated controllers run the firmware's portable core (firmware/core).
target_compile_definitions(arm_sim PRIVATE ARM_HAVE_FIRMWARE_CORE=1)

# Everything, for the tools and the tests.
add_library(arm INTERFACE)
add_library(arm::arm ALIAS arm)
foreach(part ${ARM_PARTS})
  target_link_libraries(arm INTERFACE arm_${part})
endforeach()
