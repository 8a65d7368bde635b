# tools/common: what every tool shares (records, options, exit codes, output).
file(GLOB ARMCLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(armcli STATIC ${ARMCLI_SOURCES})
target_include_directories(armcli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(armcli PUBLIC arm CLI11::CLI11 fmt::fmt)
target_compile_definitions(armcli PRIVATE ARMKIT_VERSION="${PROJECT_VERSION}")

# One executable per tools/arm-*/ directory; each has its own CMakeLists.txt.
file(GLOB ARM_TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/arm-*)
foreach(dir ${ARM_TOOL_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
