// The safety property (safety_property.hpp) under CTest, with the normal compiler: CASES cases of
// 96 pseudo-random bytes each from a fixed seed (std::mt19937, the same cases on every run).
//
//   safety_property_run [CASES [SEED]]        (default 20000 cases, seed 1)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "safety_property.hpp"

int main(int argc, char** argv) {
    const long cases = argc > 1 ? std::atol(argv[1]) : 20000;
    const unsigned seed = argc > 2 ? unsigned(std::atol(argv[2])) : 1;
    if (cases <= 0) {
        std::fprintf(stderr, "safety_property_run: CASES must be above 0\n");
        return 2;
    }
    std::mt19937 rng(seed);
    long sent = 0, refused = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long c = 0; c < cases; ++c) {
        std::vector<uint8_t> input(96);
        for (auto& b : input) b = uint8_t(rng());
        const arm::safety_test::CaseResult r = arm::safety_test::run_case(input);
        sent += r.sent;
        refused += r.refused;
        if (!r.failure.empty()) {
            std::fprintf(stderr, "safety property violated in case %ld (seed %u) %s\n", c, seed, r.failure.c_str());
            return 1;
        }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%ld cases, %ld packets sent, %ld refused, %.2f s\n", cases, sent, refused, s);
    // A property that held because nothing was sent, or nothing refused, tested nothing.
    return sent > 0 && refused > 0 ? 0 : 1;
}
