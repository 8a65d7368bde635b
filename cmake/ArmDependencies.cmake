# Every dependency comes from a Debian package. A missing one stops the configure step with one
# line naming the package to install (scripts/setup installs them all).

macro(arm_require found_var what package)
  if(NOT ${found_var})
    message(FATAL_ERROR "armkit needs ${what}: install the Debian package '${package}' "
                        "(apt-get install ${package}, or run scripts/setup)")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
arm_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)
find_package(CLI11 QUIET CONFIG)
arm_require(CLI11_FOUND "CLI11" libcli11-dev)
find_package(fmt QUIET CONFIG)
arm_require(fmt_FOUND "fmt" libfmt-dev)
find_package(tomlplusplus 3 QUIET CONFIG)
arm_require(tomlplusplus_FOUND "toml++ 3" libtomlplusplus-dev)
find_package(PkgConfig QUIET)
arm_require(PKG_CONFIG_FOUND "pkg-config" pkg-config)
pkg_check_modules(LIBSERIALPORT QUIET IMPORTED_TARGET libserialport)
arm_require(LIBSERIALPORT_FOUND "libserialport" libserialport-dev)
find_package(Threads REQUIRED)
# URDF: urdfdom is the format's reference parser (ROS's own), so robot descriptions are read as
# ROS reads them; it brings console_bridge and TinyXML.
find_package(urdfdom QUIET CONFIG)
arm_require(urdfdom_FOUND "urdfdom (the URDF parser)" liburdfdom-dev)

if(ARM_BUILD_TESTS OR ARM_BUILD_BENCH)
  find_package(orocos_kdl QUIET)
  arm_require(orocos_kdl_FOUND "KDL (the peer the kinematics is checked against)" liborocos-kdl-dev)
endif()
if(ARM_BUILD_TESTS)
  find_package(GTest QUIET)
  arm_require(GTest_FOUND "GoogleTest" libgtest-dev)
  # The URDF tests' peers: kdl_parser (ROS's URDF-to-KDL reader; found as a library, since its
  # catkin config would pull in the whole ROS 1 CMake world) and urdfdom's check_urdf.
  find_library(ARM_KDL_PARSER_LIBRARY kdl_parser)
  find_path(ARM_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
  arm_require(ARM_KDL_PARSER_LIBRARY "kdl_parser (the URDF tests' peer)" libkdl-parser-dev)
  arm_require(ARM_KDL_PARSER_INCLUDE_DIR "kdl_parser's headers" libkdl-parser-dev)
  find_program(ARM_CHECK_URDF check_urdf)
  arm_require(ARM_CHECK_URDF "check_urdf (the URDF tests' validator)" liburdfdom-tools)
endif()
if(ARM_BUILD_BENCH)
  find_package(benchmark QUIET)
  arm_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev)
endif()
