# Fuzz targets (libFuzzer) and their corpus replay. With the normal compiler each target is
# linked with replay_main.cpp and registered as a CTest test replaying corpus/<target>/*.
# With -DARM_BUILD_FUZZERS=ON and clang (scripts/fuzz), the real fuzzers are built as well.
set(ARM_FUZZ_TARGETS fuzz_framer fuzz_dxl fuzz_dc fuzz_capture_hex fuzz_capture_socat
                     fuzz_capture_interceptty fuzz_capture_auto fuzz_motion fuzz_safety)
foreach(t ${ARM_FUZZ_TARGETS})
  add_executable(${t}_replay ${t}.cpp replay_main.cpp)
  arm_target_warnings(${t}_replay)
  target_link_libraries(${t}_replay PRIVATE arm)
  add_test(NAME fuzz.${t} COMMAND ${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(ARM_BUILD_FUZZERS)
    add_executable(${t} ${t}.cpp)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${t} PRIVATE arm)
  endif()
endforeach()

# The safety property of fuzz_safety over fixed-seed pseudo-random cases, a few seconds with the
# normal compiler (tests/fuzz/safety_property.hpp).
add_executable(safety_property_run safety_property_main.cpp)
arm_target_warnings(safety_property_run)
target_link_libraries(safety_property_run PRIVATE arm)
add_test(NAME fuzz.safety_property COMMAND safety_property_run 20000 1)
set_tests_properties(fuzz.safety_property PROPERTIES TIMEOUT 120)
