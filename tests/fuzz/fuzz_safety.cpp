// libFuzzer target: the safety property of arm-send's request guard (safety_property.hpp) over
// packet sequences built from the input. A violation aborts, printing what broke.
#include <cstdio>
#include <cstdlib>

#include "safety_property.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const arm::safety_test::CaseResult r = arm::safety_test::run_case({data, size});
    if (!r.failure.empty()) {
        std::fprintf(stderr, "safety property violated %s\n", r.failure.c_str());
        std::abort();
    }
    return 0;
}
