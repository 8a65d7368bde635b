# The core library: every .cpp under src/ (one concept per file, see docs/architecture.md).
file(GLOB_RECURSE ARM_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(arm STATIC ${ARM_LIB_SOURCES})
add_library(arm::arm ALIAS arm)
target_include_directories(arm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(arm PUBLIC cxx_std_20)
target_link_libraries(arm
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus PkgConfig::LIBSERIALPORT Threads::Threads)
