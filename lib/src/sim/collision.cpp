// Colliding transmissions on the simulated line (collision.hpp).
#include "arm/sim/collision.hpp"

#include <algorithm>

namespace arm::sim {

namespace {

constexpr int kBitsPerByte = 10;  // 8N1: start, eight data bits, stop

// Line level at bit time `t` of a burst whose first start bit is at bit time `offset`: 1 while
// idle, before and after it.
bool level(const std::vector<std::uint8_t>& burst, long offset, long t) {
    const long i = t - offset;
    if (i < 0 || i >= static_cast<long>(burst.size()) * kBitsPerByte) return true;
    const long bit = i % kBitsPerByte;
    if (bit == 0) return false;                 // start bit
    if (bit == kBitsPerByte - 1) return true;   // stop bit
    return (burst[i / kBitsPerByte] >> (bit - 1)) & 1;
}

}  // namespace

std::vector<std::uint8_t> collide(std::span<const std::vector<std::uint8_t>> bursts) {
    long length = 0;  // bit times until every burst has ended
    for (size_t k = 0; k < bursts.size(); ++k)
        length = std::max(length, static_cast<long>(k + bursts[k].size() * kBitsPerByte));
    const auto line = [&](long t) {
        bool high = true;
        for (size_t k = 0; k < bursts.size(); ++k) high = high && level(bursts[k], static_cast<long>(k), t);
        return high;
    };
    std::vector<std::uint8_t> out;
    for (long t = 0; t < length;) {
        if (line(t)) {
            ++t;  // idle: wait for a start bit
            continue;
        }
        std::uint8_t byte = 0;
        for (int b = 0; b < 8; ++b)
            if (line(t + 1 + b)) byte |= static_cast<std::uint8_t>(1u << b);
        out.push_back(byte);
        t += kBitsPerByte;  // past the stop bit, read or not
    }
    return out;
}

}  // namespace arm::sim
