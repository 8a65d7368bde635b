// The framer on Protocol 2.0 frames among 1.0 and DC frames (one stream of unknown kind): the
// FF FF FD 00 header, the CRC-16, LEN bounds and byte stuffing, with the framer's properties
// (constant memory, output independent of how the stream is cut into chunks).
#include <gtest/gtest.h>

#include <random>

#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/framer.hpp"

using namespace arm;
using stream::Event;
using Bytes = std::vector<uint8_t>;

namespace {

struct Out {
    Event::Type type;
    uint64_t offset, size;
    uint8_t readings;
    Bytes bytes;
    stream::Reject reject;
    uint16_t checksum, expected;
    bool operator==(const Out&) const = default;
};

std::vector<Out> run(const Bytes& data, size_t chunk, stream::Protocols p = stream::Protocols::all) {
    stream::Framer f(p);
    std::vector<Out> out;
    Event e;
    auto take = [&] {
        while (f.next(e))
            out.push_back({e.type, e.offset, e.size, e.readings, {e.bytes.begin(), e.bytes.end()},
                           e.reject, e.reject_checksum, e.reject_expected});
    };
    for (size_t i = 0; i < data.size(); i += chunk) {
        f.feed(std::span(data).subspan(i, std::min(chunk, data.size() - i)));
        take();
    }
    f.finish();
    take();
    return out;
}

void append(Bytes& a, const Bytes& b) { a.insert(a.end(), b.begin(), b.end()); }

// A random 2.0 packet of the builders, its data drawn so that FF FF FD (stuffed) occurs often.
Bytes random_dxl2(std::mt19937& rng) {
    std::uniform_int_distribution<int> byte(0, 255), kind(0, 4), n(1, 12);
    auto data = [&] {
        Bytes d(size_t(n(rng)));
        for (auto& b : d) {
            const int r = byte(rng);
            b = r < 60 ? 0xFF : r < 100 ? 0xFD : uint8_t(byte(rng));
        }
        return d;
    };
    const uint8_t id = uint8_t(byte(rng) % 253);
    switch (kind(rng)) {
        case 0: return dxl2::write(id, uint16_t(byte(rng) * 3), data());
        case 1: return dxl2::read(id, 132, 4);
        case 2: return dxl2::status(id, uint8_t(byte(rng) & 0x87), data());
        case 3: {
            const dxl2::Reply r[] = {{1, 0, data()}, {2, 0x80, data()}};
            return dxl2::fast_read_reply(r);  // never stuffed: may hold FF FF FD as it is
        }
        default: {
            const uint8_t ids[] = {1, 2, 3};
            return dxl2::sync_read(116, 4, ids, byte(rng) & 1);
        }
    }
}

}  // namespace

// One of each protocol in a row, with junk between: each found at its offset with its reading.
TEST(StreamDxl2, MixedBusFramesAtTheirOffsets) {
    Bytes s = {0x11, 0x22};
    append(s, dxl2::ping(1));                   // at 2, 10 bytes
    append(s, dxl::ping(1));                    // at 12, 6 bytes
    append(s, {0x33});                          // junk at 18
    append(s, dc::joint_write(3, 1, 64, 540));  // at 19, 10 bytes
    append(s, dxl2::status(1, 0x80, dxl2::value_bytes(2048, 4)));  // at 29
    for (size_t chunk : {size_t(1), size_t(3), size_t(7), s.size()}) {
        const auto out = run(s, chunk);
        ASSERT_EQ(out.size(), 6u) << chunk;
        EXPECT_EQ(out[0].type, Event::Type::junk);
        EXPECT_EQ(out[1].offset, 2u);
        EXPECT_EQ(out[1].readings, stream::kDxl2Instruction);
        EXPECT_EQ(out[2].offset, 12u);
        EXPECT_TRUE(out[2].readings & stream::kDxlInstruction);
        EXPECT_EQ(out[3].offset, 18u);
        EXPECT_EQ(out[3].type, Event::Type::junk);
        EXPECT_EQ(out[4].offset, 19u);
        EXPECT_TRUE(out[4].readings & stream::kDcRequest);
        EXPECT_EQ(out[5].offset, 29u);
        EXPECT_EQ(out[5].readings, stream::kDxl2Status);
        EXPECT_EQ(out[5].size, 15u);  // header 4, id, LEN 2, 55, error, 4 data, CRC 2
    }
}

TEST(StreamDxl2, OnlyTheChosenProtocols) {
    Bytes s = dxl2::ping(1);
    append(s, dxl::ping(2));
    const auto v1 = run(s, s.size(), stream::Protocols::both);
    ASSERT_EQ(v1.size(), 2u);
    EXPECT_EQ(v1[0].type, Event::Type::junk);  // the 2.0 PING is no 1.0 or DC packet
    EXPECT_EQ(v1[0].size, 10u);
    const auto v2 = run(s, s.size(), stream::Protocols::dynamixel2);
    ASSERT_EQ(v2.size(), 2u);
    EXPECT_EQ(v2[0].type, Event::Type::frame);
    EXPECT_EQ(v2[1].type, Event::Type::junk);
}

// A wrong CRC is junk with both CRCs named: PING id 1 is FF FF FD 00 01 03 00 01 19 4E
// (DynamixelSDK's bytes, tests/vectors), CRC 0x4E19.
TEST(StreamDxl2, BadCrcNamesBothCrcs) {
    Bytes p = dxl2::ping(1);
    ASSERT_EQ(p, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
    p[8] = 0x18;
    const auto out = run(p, p.size());
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].type, Event::Type::junk);
    EXPECT_EQ(out[0].reject, stream::Reject::bad_checksum);
    EXPECT_EQ(out[0].checksum, 0x4E18);
    EXPECT_EQ(out[0].expected, 0x4E19);
}

// A body holding FF FF FD not followed by the stuffing FD is no packet of a 2.0 sender, even with
// a CRC that holds; the combined fast-read reply (id FE, status) is never stuffed and is taken.
TEST(StreamDxl2, StuffingRespected) {
    const uint8_t raw[] = {0xFF, 0xFF, 0xFD, 0x00};
    Bytes unstuffed = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x00, 0x01};
    unstuffed.insert(unstuffed.end(), std::begin(raw), std::end(raw));
    const uint16_t crc = dxl2::crc16(unstuffed);
    unstuffed.push_back(uint8_t(crc));
    unstuffed.push_back(uint8_t(crc >> 8));
    const auto bad = run(unstuffed, unstuffed.size());
    ASSERT_FALSE(bad.empty());
    EXPECT_EQ(bad[0].type, Event::Type::junk);
    EXPECT_EQ(bad[0].reject, stream::Reject::bad_fields);
    // The same write built by the codec: stuffed (one FD more), a frame.
    const Bytes good = dxl2::write(1, 0x0100, raw);
    EXPECT_EQ(good.size(), unstuffed.size() + 1);
    const auto ok = run(good, 2);
    ASSERT_EQ(ok.size(), 1u);
    EXPECT_EQ(ok[0].type, Event::Type::frame);
    const dxl2::Reply r[] = {{1, 0, Bytes{0xFF, 0xFF, 0xFD, 0x00}}, {2, 0, Bytes{1, 2, 3, 4}}};
    const Bytes fast = dxl2::fast_read_reply(r);
    const auto f = run(fast, 5);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].readings, stream::kDxl2Status);
}

// LEN below 3 or a packet above 1024 bytes is no candidate: the bytes become junk at once rather
// than holding the stream; a packet of exactly 1024 bytes is one, across any chunking.
TEST(StreamDxl2, LengthBounds) {
    Bytes small = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x02, 0x00, 0x01, 0x00, 0x00};
    EXPECT_EQ(run(small, small.size())[0].type, Event::Type::junk);
    // LEN 1018: 1018 + 7 = 1025 bytes.
    Bytes big = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0xFA, 0x03};
    const auto out = run(big, big.size());
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out[0].reject, stream::Reject::none);  // not truncated: refused at its LEN
    // WRITE of 1012 data bytes: header 4, id, LEN 2, INST, address 2, data, CRC 2 = 1024 bytes.
    Bytes data(1012, 0x5A);
    const Bytes max = dxl2::write(7, 0, data);
    ASSERT_EQ(max.size(), dxl2::kMaxPacketSize);
    Bytes s = {0x01};
    append(s, max);
    append(s, dxl2::ping(7));
    for (size_t chunk : {size_t(1), size_t(100), size_t(1023), s.size()}) {
        const auto o = run(s, chunk);
        ASSERT_EQ(o.size(), 3u) << chunk;
        EXPECT_EQ(o[1].size, dxl2::kMaxPacketSize) << chunk;
        EXPECT_EQ(o[2].offset, 1 + dxl2::kMaxPacketSize) << chunk;
    }
}

// Random mixes of the three protocols and garbage: every embedded packet at its offset, and the
// same events whatever the chunking.
TEST(StreamDxl2Property, MixedStreamsIndependentOfChunking) {
    std::mt19937 rng(1414);
    std::uniform_int_distribution<int> byte(0, 255), gap(0, 20), chunk(1, 200), which(0, 2);
    for (int round = 0; round < 200; ++round) {
        Bytes s;
        std::vector<std::pair<size_t, Bytes>> embedded;
        for (int k = 0; k < 15; ++k) {
            for (int g = gap(rng); g > 0; --g) {
                uint8_t b;
                do b = uint8_t(byte(rng)); while (b == 0xFF || b == 0x05);
                s.push_back(b);
            }
            const int w = which(rng);
            const Bytes p = w == 0 ? random_dxl2(rng)
                            : w == 1 ? dxl::ping(uint8_t(byte(rng) % 200))
                                     : dc::joint_write(uint8_t(1 + byte(rng) % 12), 1, 64, 540);
            embedded.emplace_back(s.size(), p);
            append(s, p);
        }
        const auto whole = run(s, s.size());
        EXPECT_EQ(run(s, size_t(chunk(rng))), whole) << "round " << round;
        EXPECT_EQ(run(s, 1), whole) << "round " << round;
        std::vector<Out> frames;
        for (const auto& o : whole)
            if (o.type == Event::Type::frame) frames.push_back(o);
        ASSERT_EQ(frames.size(), embedded.size()) << "round " << round;
        for (size_t k = 0; k < frames.size(); ++k) {
            EXPECT_EQ(frames[k].offset, embedded[k].first) << "round " << round;
            EXPECT_EQ(frames[k].bytes, embedded[k].second) << "round " << round;
        }
    }
}

// Constant memory: the framer holds one carry of the longest packet (Protocol 2.0's 1024 bytes)
// and one copy of a frame, whatever it is fed.
TEST(StreamDxl2, MemoryIsTwoLongestPacketsAndSmallChange) {
    static_assert(stream::kMaxFrame == dxl2::kMaxPacketSize);
    EXPECT_LT(sizeof(stream::Framer), 2 * stream::kMaxFrame + 1024);
}
