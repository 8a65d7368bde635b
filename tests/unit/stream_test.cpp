// The streaming framer: offsets, junk spans, chunking, resynchronisation (dc-protocol.md).
#include <gtest/gtest.h>

#include "arm/dc_protocol.hpp"
#include "arm/dxl.hpp"
#include "arm/stream.hpp"

using namespace arm;
using stream::Event;

namespace {

struct Out {
    Event::Type type;
    uint64_t offset, size;
    std::vector<uint8_t> bytes;
    stream::Reject reject;
    bool operator==(const Out& o) const {
        return type == o.type && offset == o.offset && size == o.size && bytes == o.bytes &&
               reject == o.reject;
    }
};

std::vector<Out> run(const std::vector<uint8_t>& data, size_t chunk,
                     stream::Protocols p = stream::Protocols::both) {
    stream::Framer f(p);
    std::vector<Out> out;
    Event e;
    for (size_t i = 0; i < data.size(); i += chunk) {
        f.feed(std::span(data).subspan(i, std::min(chunk, data.size() - i)));
        while (f.next(e)) out.push_back({e.type, e.offset, e.size, {e.bytes.begin(), e.bytes.end()}, e.reject});
    }
    f.finish();
    while (f.next(e)) out.push_back({e.type, e.offset, e.size, {e.bytes.begin(), e.bytes.end()}, e.reject});
    return out;
}

void append(std::vector<uint8_t>& a, const std::vector<uint8_t>& b) { a.insert(a.end(), b.begin(), b.end()); }

}  // namespace

TEST(Stream, FramesAndJunkWithOffsets) {
    std::vector<uint8_t> s = {0x12, 0x34};
    append(s, dxl::ping(1));                    // at 2, 6 bytes
    append(s, {0xFF, 0x00});                    // junk at 8
    append(s, dc::joint_write(3, 1, 64, 540));  // at 10
    auto bad = dc::joint_write(4, 1, 64, 540);
    bad.back() ^= 0x01;
    append(s, bad);                             // junk at 20 (bad checksum)
    dc::ArmPacket a;
    a.arm = 1;
    a.count = 1;
    a.joints[0] = {3, dc::Instr::write, 1, 64, 540};
    append(s, dc::arm_packet(a));               // at 30
    auto out = run(s, s.size());
    ASSERT_EQ(out.size(), 6u);
    EXPECT_EQ(out[0].type, Event::Type::junk);
    EXPECT_EQ(out[0].offset, 0u);
    EXPECT_EQ(out[0].size, 2u);
    EXPECT_EQ(out[1].type, Event::Type::frame);
    EXPECT_EQ(out[1].offset, 2u);
    EXPECT_EQ(out[1].bytes, dxl::ping(1));
    EXPECT_EQ(out[2].offset, 8u);
    EXPECT_EQ(out[2].size, 2u);
    EXPECT_EQ(out[3].offset, 10u);
    EXPECT_EQ(out[3].size, 10u);
    EXPECT_EQ(out[4].type, Event::Type::junk);
    EXPECT_EQ(out[4].offset, 20u);
    EXPECT_EQ(out[4].size, 10u);
    EXPECT_EQ(out[4].reject, stream::Reject::bad_checksum);
    EXPECT_EQ(out[5].offset, 30u);
    EXPECT_EQ(out[5].size, 10u);
}

TEST(Stream, ChunkSizeDoesNotMatter) {
    std::vector<uint8_t> s;
    for (int i = 0; i < 20; ++i) {
        append(s, dxl::read(uint8_t(i), 36, 2));
        s.push_back(uint8_t(0x05));
        append(s, dxl::status(uint8_t(i), 0, dxl::le_bytes(uint16_t(i * 40))));
        s.push_back(0xFF);
        append(s, dc::joint_read(uint8_t(1 + i % 12)));
    }
    std::vector<uint8_t> big(200, 0);
    append(s, dxl::write(1, 30, big));
    s.push_back(0xFF);
    s.push_back(0xFF);  // truncated at the end
    auto whole = run(s, s.size());
    for (size_t chunk : {1u, 2u, 3u, 7u, 64u, 251u}) EXPECT_EQ(run(s, chunk), whole) << chunk;
    EXPECT_EQ(whole.back().type, Event::Type::junk);
    EXPECT_EQ(whole.back().reject, stream::Reject::truncated);
}

TEST(Stream, ResyncInsideFalseHeader) {
    // FF FF FF 01 02 01 FB: the first FF cannot start a packet (the id would be FF).
    std::vector<uint8_t> s = {0xFF};
    append(s, dxl::ping(1));
    auto out = run(s, 1);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].size, 1u);
    EXPECT_EQ(out[1].offset, 1u);
}

TEST(Stream, OneProtocolOnly) {
    dc::ArmPacket a;
    a.arm = 2;
    a.count = 1;
    a.joints[0] = {7, dc::Instr::read, 0, 0, 0};
    auto bytes = dc::arm_packet(a);
    auto dxl_only = run(bytes, 4, stream::Protocols::dynamixel);
    ASSERT_EQ(dxl_only.size(), 1u);
    EXPECT_EQ(dxl_only[0].type, Event::Type::junk);
    auto dc_only = run(bytes, 4, stream::Protocols::dc);
    ASSERT_EQ(dc_only.size(), 1u);
    EXPECT_EQ(dc_only[0].type, Event::Type::frame);
    // A Dynamixel SYNC_WRITE (LEN > 6) is no DC packet.
    auto sw = dxl::sync_write(30, 2, std::vector<dxl::SyncWriteEntry>{{1, {0, 2}}, {2, {0, 2}}});
    EXPECT_EQ(run(sw, 3, stream::Protocols::dc)[0].type, Event::Type::junk);
    EXPECT_EQ(run(sw, 3, stream::Protocols::dynamixel)[0].type, Event::Type::frame);
}

TEST(Stream, LongJunkKeepsPreviewOnly) {
    std::vector<uint8_t> s(100000, 0x11);
    append(s, dxl::ping(2));
    auto out = run(s, 4096);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].size, 100000u);
    EXPECT_EQ(out[0].bytes.size(), stream::kJunkPreview);
    EXPECT_EQ(out[1].offset, 100000u);
}
