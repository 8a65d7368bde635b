// The decoder's tests: packets through one text::Printer, each a frame of its own at the offset
// after the one before it, as arm-packet-decode frames a conversation; the lines joined.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "arm/protocol/framer.hpp"
#include "arm/protocol/packet_text.hpp"

namespace arm::test {

inline std::string print_frames(const std::vector<std::vector<std::uint8_t>>& packets, const text::Options& options,
                                stream::Protocols protocols) {
    text::Printer printer(options);
    fmt::memory_buffer out;
    std::uint64_t offset = 0;
    for (const auto& p : packets) {
        stream::Event ev;
        ev.type = stream::Event::Type::frame;
        ev.offset = offset;
        ev.size = p.size();
        ev.bytes = p;
        ev.readings = stream::evaluate(p, protocols, true).readings;
        EXPECT_NE(ev.readings, 0) << "not a frame";
        printer.event(ev, text::Origin{offset, text::Direction::unknown, {}}, out);
        offset += p.size();
    }
    return std::string(out.data(), out.size());
}

}  // namespace arm::test
