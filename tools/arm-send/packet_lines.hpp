// What both of arm-send's sessions (an arm model's, and Protocol 2.0 servos without an arm) print
// a packet with: arm-packet-decode's line without its origin, and the bytes in hex.
#pragma once

#include <span>
#include <string>

#include "arm/records/hex_line.hpp"

namespace armsend {

// arm-packet-decode starts a line with the capture offset and direction ("@0 > "): arm-send's
// own "#N >" / "#N <" prefix says both.
inline std::string strip_origin(std::string s) {
    if (s.starts_with("@")) {
        const size_t sp = s.find(' ');
        s.erase(0, sp == std::string::npos ? s.size() : sp + 1);
        if (s.size() >= 2 && (s[0] == '>' || s[0] == '<') && s[1] == ' ') s.erase(0, 2);
    }
    return s;
}

inline std::string hex_of(std::span<const std::uint8_t> b) {
    std::string s;
    arm::records::append_hex_bytes(s, b, false);
    return s;
}

}  // namespace armsend
