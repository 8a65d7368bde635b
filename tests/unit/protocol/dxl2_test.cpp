// Dynamixel Protocol 2.0 codec (dxl2.hpp), held against three independent references:
// - bytes captured from ROBOTIS DynamixelSDK's serial port (tests/vectors/dxl2-sdk-instructions.txt):
//   every line of the file must be matched by the builder for its SDK call;
// - the worked examples of the ROBOTIS e-manual (docs/en/dxl/protocol2.md), status packets and
//   the combined fast-read replies included;
// - the published check value of CRC-16 with polynomial 0x8005 (CRC-16/BUYPASS: "123456789"
//   gives 0xFEE8), and hand-worked stuffing.
#include "arm/protocol/dxl2.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>

using namespace arm::dxl2;

namespace {

Bytes hex(std::string_view text) {
    Bytes out;
    std::istringstream in{std::string(text)};
    std::string byte;
    while (in >> byte) out.push_back(static_cast<uint8_t>(std::stoul(byte, nullptr, 16)));
    return out;
}

std::string vectors_path() {
    const char* src = std::getenv("ARM_SRC");
    return std::string(src ? src : ARM_SOURCE_DIR) + "/tests/vectors/dxl2-sdk-instructions.txt";
}

// The SDK call of each captured line, as this codec's builder.
const std::map<std::string, std::function<Bytes()>>& sdk_calls() {
    static const std::map<std::string, std::function<Bytes()>> calls = {
        {"ping(id 1)", [] { return ping(1); }},
        {"ping(id 7)", [] { return ping(7); }},
        {"broadcastPing", [] { return ping(kBroadcastId); }},
        {"readTx(id 1, addr 132, len 4)", [] { return read(1, 132, 4); }},
        {"readTx(id 3, addr 126, len 2)", [] { return read(3, 126, 2); }},
        {"write1ByteTxOnly(id 1, addr 64, 1)", [] { return write(1, 64, value_bytes(1, 1)); }},
        {"write2ByteTxOnly(id 2, addr 84, 800)", [] { return write(2, 84, value_bytes(800, 2)); }},
        {"write4ByteTxOnly(id 1, addr 116, 2048)", [] { return write(1, 116, value_bytes(2048, 4)); }},
        {"write4ByteTxOnly(id 254, addr 116, 0)", [] { return write(kBroadcastId, 116, value_bytes(0, 4)); }},
        {"regWriteTxOnly(id 3, addr 116, 4 bytes 1000)", [] { return reg_write(3, 116, value_bytes(1000, 4)); }},
        {"action(id 254)", [] { return action(kBroadcastId); }},
        {"reboot(id 1)", [] { return reboot(1); }},
        {"factoryReset(id 1, 0xFF)", [] { return factory_reset(1, FactoryResetOption::all); }},
        {"factoryReset(id 2, 0x01)", [] { return factory_reset(2, FactoryResetOption::except_id); }},
        {"factoryReset(id 3, 0x02)", [] { return factory_reset(3, FactoryResetOption::except_id_and_baud); }},
        {"clearMultiTurn(id 1)", [] { return clear_multi_turn(1); }},
        {"GroupSyncRead(addr 132, len 4, ids 1 2 3).txPacket",
         [] { const uint8_t ids[] = {1, 2, 3}; return sync_read(132, 4, ids); }},
        {"GroupSyncWrite(addr 116, len 4, 1=1000 2=2000 3=3000).txPacket",
         [] {
             const SyncWriteEntry e[] = {{1, value_bytes(1000, 4)}, {2, value_bytes(2000, 4)},
                                         {3, value_bytes(3000, 4)}};
             return sync_write(116, 4, e);
         }},
        {"GroupBulkRead(1:132/4, 2:126/2).txPacket",
         [] { const BulkReadEntry e[] = {{1, 132, 4}, {2, 126, 2}}; return bulk_read(e); }},
        {"GroupBulkWrite(1:116=100, 2:116=200).txPacket",
         [] {
             const BulkWriteEntry e[] = {{1, 116, value_bytes(100, 4)}, {2, 116, value_bytes(200, 4)}};
             return bulk_write(e);
         }},
    };
    return calls;
}

TEST(Dxl2Sdk, EveryCapturedInstructionIsByteIdentical) {
    std::ifstream in(vectors_path());
    ASSERT_TRUE(in) << vectors_path();
    std::string line;
    int checked = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto bar = line.find(" | ");
        ASSERT_NE(bar, std::string::npos) << line;
        const std::string call = line.substr(0, bar);
        const auto it = sdk_calls().find(call);
        ASSERT_NE(it, sdk_calls().end()) << "no builder for the SDK call '" << call << "'";
        EXPECT_EQ(it->second(), hex(line.substr(bar + 3))) << call;
        ++checked;
    }
    // Every call the test knows is in the file, and the other way round.
    EXPECT_EQ(checked, static_cast<int>(sdk_calls().size()));
}

TEST(Dxl2Crc, PublishedCheckValue) {
    const std::string_view check = "123456789";
    const Bytes b(check.begin(), check.end());
    EXPECT_EQ(crc16(b), 0xFEE8);
    // Continuing a CRC over a split is the CRC of the whole.
    EXPECT_EQ(crc16(std::span(b).subspan(4), crc16(std::span(b).first(4))), 0xFEE8);
}

// The e-manual's examples (docs/en/dxl/protocol2.md): instruction packets the SDK file does
// not cover, and the status packets servos send back.
TEST(Dxl2Manual, InstructionExamples) {
    EXPECT_EQ(read(1, 132, 4), hex("FF FF FD 00 01 07 00 02 84 00 04 00 1D 15"));
    EXPECT_EQ(write(1, 116, value_bytes(512, 4)), hex("FF FF FD 00 01 09 00 03 74 00 00 02 00 00 CA 89"));
    EXPECT_EQ(reg_write(1, 104, value_bytes(200, 4)), hex("FF FF FD 00 01 09 00 04 68 00 C8 00 00 00 AE 8E"));
    EXPECT_EQ(action(1), hex("FF FF FD 00 01 03 00 05 02 CE"));
    EXPECT_EQ(factory_reset(1, FactoryResetOption::except_id), hex("FF FF FD 00 01 04 00 06 01 A1 E6"));
    EXPECT_EQ(control_table_backup(1, BackupOperation::store),
              hex("FF FF FD 00 01 08 00 20 01 43 54 52 4C 16 F5"));
    // The e-manual prints 92 F5 for the restore example; the CRC of its bytes (the same
    // polynomial that gives every other example and the check value) is 9E F5.
    EXPECT_EQ(control_table_backup(1, BackupOperation::restore),
              hex("FF FF FD 00 01 08 00 20 02 43 54 52 4C 9E F5"));
    const uint8_t two[] = {1, 2}, three[] = {3, 7, 4};
    EXPECT_EQ(sync_read(132, 4, two), hex("FF FF FD 00 FE 09 00 82 84 00 04 00 01 02 CE FA"));
    EXPECT_EQ(sync_read(132, 4, three, true), hex("FF FF FD 00 FE 0A 00 8A 84 00 04 00 03 07 04 20 F2"));
    const SyncWriteEntry sw[] = {{1, value_bytes(150, 4)}, {2, value_bytes(170, 4)}};
    EXPECT_EQ(sync_write(116, 4, sw),
              hex("FF FF FD 00 FE 11 00 83 74 00 04 00 01 96 00 00 00 02 AA 00 00 00 82 87"));
    const BulkReadEntry br[] = {{1, 144, 2}, {2, 146, 1}};
    EXPECT_EQ(bulk_read(br), hex("FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05"));
    const BulkWriteEntry bw[] = {{1, 32, value_bytes(160, 2)}, {2, 31, value_bytes(80, 1)}};
    EXPECT_EQ(bulk_write(bw),
              hex("FF FF FD 00 FE 10 00 93 01 20 00 02 00 A0 00 02 1F 00 01 00 50 B7 68"));
    // The fast bulk read example: the e-manual prints the fast sync read's CRC (20 F2) under
    // it; the CRC of its own bytes is 0xDA2D, sent DA 2D.
    const BulkReadEntry fbr[] = {{3, 132, 4}, {7, 124, 2}, {4, 146, 1}};
    EXPECT_EQ(bulk_read(fbr, true),
              hex("FF FF FD 00 FE 12 00 9A 03 84 00 04 00 07 7C 00 02 00 04 92 00 01 00 DA 2D"));
}

TEST(Dxl2Manual, StatusExamplesParse) {
    // PING of an XM430-W210: model 1030 (06 04), firmware 38.
    const auto pong = parse_packet(hex("FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"));
    ASSERT_EQ(pong.status, ParseStatus::ok);
    const auto reply = status_reply(pong.frame);
    ASSERT_TRUE(reply);
    EXPECT_EQ(reply->id, 1);
    EXPECT_EQ(reply->error, 0);
    EXPECT_EQ(value_of(std::span(reply->data).first(2)), 1030u);
    EXPECT_EQ(reply->data[2], 38);
    EXPECT_EQ(status(1, 0, reply->data), hex("FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"));
    // Present position 166 of id 1, and of id 2 2079 (sync read replies).
    EXPECT_EQ(status(1, 0, value_bytes(166, 4)), hex("FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0"));
    EXPECT_EQ(status(2, 0, value_bytes(2079, 4)), hex("FF FF FD 00 02 08 00 55 00 1F 08 00 00 BA BE"));
    // An empty status (WRITE, ACTION, REBOOT, ...).
    EXPECT_EQ(status(1, 0), hex("FF FF FD 00 01 04 00 55 00 A1 0C"));
    // Bulk read replies: voltage 119 (2 bytes) and temperature 36 (1 byte).
    EXPECT_EQ(status(1, 0, value_bytes(119, 2)), hex("FF FF FD 00 01 06 00 55 00 77 00 C3 69"));
    EXPECT_EQ(status(2, 0, value_bytes(36, 1)), hex("FF FF FD 00 02 05 00 55 00 24 8B A9"));
}

// Fast Sync Read of present position from XC330s 3, 7 and 4: one packet, each servo's slot
// carrying the running CRC of the line so far; the last is the packet's own CRC.
TEST(Dxl2Manual, FastSyncReadReply) {
    const Bytes wire = hex("FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 "
                           "00 07 1F 08 00 00 16 CA 00 04 FF 03 00 00 D1 9E");
    const Reply replies[] = {{3, 0, value_bytes(166, 4)}, {7, 0, value_bytes(2079, 4)},
                             {4, 0, value_bytes(1023, 4)}};
    EXPECT_EQ(fast_read_reply(replies), wire);
    const auto parsed = parse_packet(wire);
    ASSERT_EQ(parsed.status, ParseStatus::ok);
    EXPECT_TRUE(parsed.frame.is_fast_read_reply());
    const uint16_t lengths[] = {4, 4, 4};
    const auto slots = fast_read_slots(parsed.frame, lengths);
    ASSERT_TRUE(slots);
    ASSERT_EQ(slots->size(), 3u);
    EXPECT_EQ((*slots)[0].id, 3);
    EXPECT_EQ((*slots)[1].id, 7);
    EXPECT_EQ((*slots)[2].id, 4);
    EXPECT_EQ(value_of((*slots)[1].data), 2079u);
    // Lengths that do not fit the packet are refused, not guessed.
    const uint16_t wrong[] = {4, 4};
    EXPECT_FALSE(fast_read_slots(parsed.frame, wrong));
}

TEST(Dxl2Manual, FastBulkReadReply) {
    const Bytes wire = hex("FF FF FD 00 FE 14 00 55 00 03 A6 00 00 00 67 A4 "
                           "00 07 A5 01 24 74 00 04 1F D9 C1");
    const Reply replies[] = {{3, 0, value_bytes(166, 4)}, {7, 0, value_bytes(421, 2)},
                             {4, 0, value_bytes(31, 1)}};
    EXPECT_EQ(fast_read_reply(replies), wire);
    const auto parsed = parse_packet(wire);
    ASSERT_EQ(parsed.status, ParseStatus::ok);
    const uint16_t lengths[] = {4, 2, 1};
    const auto slots = fast_read_slots(parsed.frame, lengths);
    ASSERT_TRUE(slots);
    EXPECT_EQ(value_of((*slots)[1].data), 421u);
    EXPECT_EQ(value_of((*slots)[2].data), 31u);
}

// Stuffing, worked by hand: writing FF FF FD 00 to address 0x0100 puts FF FF FD in the body;
// one FD is inserted after it, LEN grows by one and the CRC covers the stuffed bytes.
TEST(Dxl2Stuffing, HandWorkedWrite) {
    const uint8_t data[] = {0xFF, 0xFF, 0xFD, 0x00};
    const Bytes p = write(1, 0x0100, data);
    // 03 00 01 FF FF FD FD 00: INST, ADDR, the data with the stuffed FD; LEN = 8 + CRC = 10.
    const Bytes body = hex("FF FF FD 00 01 0A 00 03 00 01 FF FF FD FD 00");
    ASSERT_EQ(p.size(), body.size() + 2);
    EXPECT_TRUE(std::equal(body.begin(), body.end(), p.begin()));
    EXPECT_EQ(p[p.size() - 2] | (p[p.size() - 1] << 8), crc16(body));
    const auto parsed = parse_packet(p);
    ASSERT_EQ(parsed.status, ParseStatus::ok);
    EXPECT_EQ(parsed.frame.params, hex("00 01 FF FF FD 00"));
}

TEST(Dxl2Stuffing, RandomBodiesRoundTripAndNeverHoldAHeader) {
    std::mt19937 rng(2);
    // Bytes drawn mostly from FF and FD so that patterns (and runs of them) are frequent.
    const uint8_t alphabet[] = {0xFF, 0xFF, 0xFD, 0x00, 0xFD, 0x55};
    for (int k = 0; k < 20000; ++k) {
        Bytes params(rng() % 24);
        for (auto& b : params) b = alphabet[rng() % std::size(alphabet)];
        const Bytes p = packet(static_cast<uint8_t>(rng() % 253), Instruction::write, params);
        const auto parsed = parse_packet(p);
        ASSERT_EQ(parsed.status, ParseStatus::ok);
        ASSERT_EQ(parsed.frame.params, params);
        ASSERT_EQ(parsed.frame.size, p.size());
        // After the header, FF FF FD is always followed by the stuffed FD.
        for (size_t i = 4; i + 3 < p.size() - 2; ++i)
            if (p[i] == 0xFF && p[i + 1] == 0xFF && p[i + 2] == 0xFD) {
                ASSERT_EQ(p[i + 3], 0xFD) << k;
            }
    }
}

TEST(Dxl2Parse, RejectsWhatIsNotAPacket) {
    Bytes p = ping(1);
    EXPECT_EQ(parse_packet(std::span(p).first(3)).status, ParseStatus::incomplete);
    const auto part = parse_packet(std::span(p).first(8));
    EXPECT_EQ(part.status, ParseStatus::incomplete);
    EXPECT_EQ(part.needed, p.size());
    Bytes bad_crc = p;
    bad_crc.back() ^= 0x01;
    const auto crc = parse_packet(bad_crc);
    EXPECT_EQ(crc.status, ParseStatus::bad_crc);
    EXPECT_EQ(crc.frame.expected_crc, 0x4E19);
    Bytes short_len = p;
    short_len[5] = 2;  // LEN below INST + CRC
    EXPECT_EQ(parse_packet(short_len).status, ParseStatus::bad_length);
    Bytes huge = p;
    huge[5] = 0xFF;
    huge[6] = 0xFF;
    EXPECT_EQ(parse_packet(huge).status, ParseStatus::bad_length);
    EXPECT_EQ(parse_packet(hex("FF FF FF FD 00 01")).status, ParseStatus::no_header);
    EXPECT_FALSE(status_reply(parse_packet(p).frame));  // a PING is not a status
}

TEST(Dxl2Errors, NumbersAndTheAlertBit) {
    EXPECT_EQ(error_text(0x00), "none");
    EXPECT_EQ(error_text(0x04), "data_range");
    EXPECT_EQ(error_text(0x07), "access");
    EXPECT_EQ(error_text(0x80), "alert");
    EXPECT_EQ(error_text(0x83), "alert|crc");
    EXPECT_EQ(error_text(0x2A), "error_0x2a");
    EXPECT_EQ(error_number(0x85), ErrorNumber::data_length);
    EXPECT_TRUE(alert(0x85));
    EXPECT_FALSE(alert(0x05));
}

TEST(Dxl2Instructions, NamesRoundTripAndUnknownCodesAreNone) {
    int named = 0;
    for (int code = 0; code < 256; ++code) {
        const auto i = instruction_from_byte(static_cast<uint8_t>(code));
        if (!i) continue;
        ++named;
        EXPECT_EQ(static_cast<int>(*i), code);
        EXPECT_NE(to_string(*i), "?");
    }
    EXPECT_EQ(named, 16);  // the e-manual's instruction table, status included
    EXPECT_EQ(to_string(Instruction::fast_sync_read), "fast_sync_read");
}

TEST(Dxl2Build, RefusesCallerBugs) {
    EXPECT_THROW(ping(0xFD), std::invalid_argument);
    EXPECT_THROW(ping(0xFF), std::invalid_argument);
    const SyncWriteEntry short_entry[] = {{1, value_bytes(1, 2)}};
    EXPECT_THROW(sync_write(116, 4, short_entry), std::invalid_argument);
    const Bytes too_much(kMaxPacketSize, 0);
    EXPECT_THROW(write(1, 0, too_much), std::invalid_argument);
}

}  // namespace

// view_packet is parse_packet's frame without the copy: the same id, instruction and params
// (unstuffed; a combined fast-read reply as sent) for random packets full of FF and FD, and an
// empty view for bytes that hold no whole packet.
TEST(Dxl2View, AsParsePacketsFrame) {
    std::mt19937 rng(16);
    std::uniform_int_distribution<int> byte(0, 255), len(0, 40);
    std::array<uint8_t, kMaxPacketSize> scratch{};
    for (int i = 0; i < 20000; ++i) {
        Bytes data(size_t(len(rng)));
        for (auto& b : data) b = uint8_t(byte(rng) < 160 ? (byte(rng) & 1 ? 0xFF : 0xFD) : byte(rng));
        const Bytes p = i % 3 == 0   ? write(uint8_t(byte(rng) % 253), uint16_t(byte(rng)), data)
                        : i % 3 == 1 ? status(uint8_t(byte(rng) % 253), uint8_t(byte(rng)), data)
                                     : fast_read_reply(std::vector<Reply>{{1, 0, data}});
        const ParseResult r = parse_packet(p);
        ASSERT_EQ(r.status, ParseStatus::ok);
        const PacketView v = view_packet(p, scratch);
        EXPECT_EQ(v.id, r.frame.id);
        EXPECT_EQ(v.instruction, r.frame.instruction);
        EXPECT_EQ(Bytes(v.params.begin(), v.params.end()), r.frame.params);
        // Cut short, or with a LEN below 3: no packet.
        EXPECT_TRUE(view_packet(std::span(p).first(p.size() - 1), scratch).params.empty());
        Bytes bad = p;
        bad[5] = 2;
        bad[6] = 0;
        EXPECT_EQ(view_packet(bad, scratch).instruction, 0);
    }
}

// The slots' views: the e-manual's Fast Bulk Read reply (lengths 4, 2, 1), and lengths that do
// not fit refused.
TEST(Dxl2View, FastReadSlotViews) {
    const Bytes wire = hex("FF FF FD 00 FE 14 00 55 00 03 A6 00 00 00 67 A4 "
                           "00 07 A5 01 24 74 00 04 1F D9 C1");
    std::array<uint8_t, kMaxPacketSize> scratch{};
    const PacketView v = view_packet(wire, scratch);
    ASSERT_TRUE(v.is_fast_read_reply());
    std::array<ReplyView, 3> slots;
    const uint16_t lengths[] = {4, 2, 1};
    ASSERT_TRUE(fast_read_slot_views(v.params, lengths, slots));
    EXPECT_EQ(slots[0].id, 3);
    EXPECT_EQ(value_of(slots[0].data), 166u);
    EXPECT_EQ(slots[1].id, 7);
    EXPECT_EQ(value_of(slots[1].data), 421u);
    EXPECT_EQ(slots[2].id, 4);
    EXPECT_EQ(value_of(slots[2].data), 31u);
    const uint16_t longer[] = {4, 2, 2}, shorter[] = {4, 2};
    EXPECT_FALSE(fast_read_slot_views(v.params, longer, slots));
    EXPECT_FALSE(fast_read_slot_views(v.params, shorter, slots));
    EXPECT_FALSE(fast_read_slot_views(v.params, std::span<const uint16_t>(), slots));
}
