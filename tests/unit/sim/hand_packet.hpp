// Protocol 1.0 packets made by hand for the simulator's tests, and a servo asked one directly.
#pragma once

#include <cstdint>
#include <vector>

#include "arm/sim/dxl1_servo.hpp"
#include "arm/sim/rx64.hpp"

namespace arm::sim {

using Bytes = std::vector<std::uint8_t>;

// A packet by hand: FF FF ID LEN INSTR P.. CKS with the checksum computed here, not by dxl.hpp.
inline Bytes hand_packet(std::uint8_t id, std::uint8_t instr, std::vector<std::uint8_t> params) {
    Bytes b = {0xFF, 0xFF, id, static_cast<std::uint8_t>(params.size() + 2), instr};
    unsigned sum = id + params.size() + 2 + instr;
    for (auto p : params) {
        b.push_back(p);
        sum += p;
    }
    b.push_back(static_cast<std::uint8_t>(~sum & 0xFF));
    return b;
}

// Feeds a request to one servo and returns its reply (untimed: at once).
inline Bytes ask(Dxl1Servo& s, const Bytes& request, Nanos t = 0) {
    s.advance_to(t);
    for (auto b : request) s.on_byte(b, t);
    return s.take_tx(t);
}

inline int reg16(const Dxl1Servo& s, int a) { return s.memory()[a] | (s.memory()[a + 1] << 8); }

}  // namespace arm::sim
