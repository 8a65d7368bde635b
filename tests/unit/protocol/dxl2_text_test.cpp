// Protocol 2.0 packets as text and JSON (dxl2_text.hpp, through text::Printer): the e-manual's
// packets (docs/en/dxl/protocol2.md) and the XM430-W350's units (docs/en/dxl/x/xm430-w350.md:
// position 0.088 deg per unit, so 2048 -> 180.224 deg; present_current 2.69 mA per unit).
#include <gtest/gtest.h>

#include <vector>

#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/packet_text.hpp"
#include "arm/registry/registry.hpp"
#include "protocol/print_frames.hpp"

using namespace arm;
using Bytes = std::vector<uint8_t>;

namespace {

// One conversation through one printer, framed as arm-packet-decode frames it.
std::string print(const std::vector<Bytes>& packets, bool with_servo = true, bool json = false) {
    text::Options o;
    o.json = json;
    o.servo = with_servo ? registry::find_servo("XM430-W350") : nullptr;
    return test::print_frames(packets, o, stream::Protocols::all);
}

Bytes hex(std::string_view text) {
    Bytes out;
    for (size_t i = 0; i + 1 < text.size(); ++i) {
        if (text[i] == ' ') continue;
        out.push_back(uint8_t(std::stoul(std::string(text.substr(i, 2)), nullptr, 16)));
        ++i;
    }
    return out;
}

}  // namespace

TEST(Dxl2Text, ReadAndItsReplyNameTheRegisterAndItsDegrees) {
    // e-manual: READ id 1 present_position (132, 4); the reply 2048 (00 08 00 00).
    const auto s = print({hex("FF FF FD 00 01 07 00 02 84 00 04 00 1D 15"), dxl2::status(1, 0, dxl2::value_bytes(2048, 4))});
    EXPECT_EQ(s,
              "@0 > dxl2 read id=1 present_position/4 checksum=ok\n"
              "@14 < dxl2 status id=1 error=none present_position=2048 (180.2 deg) checksum=ok\n");
}

TEST(Dxl2Text, ErrorWithTheAlertBit) {
    // Error byte 0x84: alert (bit 7) and number 4, data range (e-manual, Status Packet).
    const auto s = print({dxl2::status(2, 0x84)});
    EXPECT_NE(s.find("dxl2 status id=2 error=alert|data_range checksum=ok"), std::string::npos) << s;
    const auto j = print({dxl2::status(2, 0x84)}, true, true);
    EXPECT_NE(j.find("\"error\":132,\"error_text\":\"alert|data_range\",\"alert\":true"), std::string::npos) << j;
}

TEST(Dxl2Text, PingReplyNamesTheModelAndItsTableThenNamesRegisters) {
    // A PING's reply: model number 1020 (FC 03, the XM430-W350), firmware 46; no --servo, so the
    // READ after it is named from the model the PING named.
    const auto s = print({dxl2::ping(1), dxl2::status(1, 0, Bytes{0xFC, 0x03, 46}), dxl2::read(1, 126, 2),
                          dxl2::status(1, 0, dxl2::value_bytes(100, 2))},
                         false);
    EXPECT_NE(s.find("model_number=1020 (XM430-W350) firmware=46"), std::string::npos) << s;
    // 100 x 2.69 mA = 269.0 mA.
    EXPECT_NE(s.find("present_current=100 (269.0 mA)"), std::string::npos) << s;
}

TEST(Dxl2Text, WithoutAServoAddressesAndBytes) {
    const auto s = print({dxl2::write(3, 116, dxl2::value_bytes(1, 4))}, false);
    EXPECT_EQ(s, "@0 > dxl2 write id=3 byte116=0x01 byte117=0x00 byte118=0x00 byte119=0x00 checksum=ok\n");
}

// The e-manual's Fast Sync Read of present_position from ids 3, 7, 4 and its combined reply:
// 166 -> 14.608 deg, 2079 -> 182.952 deg, 1023 -> 90.024 deg.
TEST(Dxl2Text, FastSyncReadReplySlotsFromTheRequestBeforeIt) {
    const Bytes request = hex("FF FF FD 00 FE 0A 00 8A 84 00 04 00 03 07 04 20 F2");
    const Bytes reply = hex("FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 "
                            "00 07 1F 08 00 00 16 CA 00 04 FF 03 00 00 D1 9E");
    const auto s = print({request, reply});
    EXPECT_NE(s.find("> dxl2 fast_sync_read id=254 3:present_position/4 7:present_position/4 "
                     "4:present_position/4"),
              std::string::npos)
        << s;
    EXPECT_NE(s.find("< dxl2 fast_read_reply id=254 [3 error=none present_position=166 (14.6 deg)] "
                     "[7 error=none present_position=2079 (183.0 deg)] [4 error=none "
                     "present_position=1023 (90.0 deg)] checksum=ok"),
              std::string::npos)
        << s;
    // Without the request the slots' lengths are unknown: the bytes as they came.
    EXPECT_NE(print({reply}).find("(no fast read before it) params=00 03 A6"), std::string::npos);
}

// The Fast Bulk Read reply: lengths 4, 2, 1 from the request (e-manual).
TEST(Dxl2Text, FastBulkReadReplyJson) {
    const Bytes request = dxl2::bulk_read(std::vector<dxl2::BulkReadEntry>{{3, 132, 4}, {7, 124, 2}, {4, 146, 1}}, true);
    const Bytes reply = hex("FF FF FD 00 FE 14 00 55 00 03 A6 00 00 00 67 A4 00 07 A5 01 24 74 00 04 1F D9 C1");
    const auto j = print({request, reply}, true, true);
    EXPECT_NE(j.find("\"slots\":[{\"id\":3,\"error\":0"), std::string::npos) << j;
    EXPECT_NE(j.find("{\"id\":7,\"error\":0,\"error_text\":\"none\",\"alert\":false,\"fields\":[{\"address\":124,\"name\":\"present_pwm\",\"value\":421"),
              std::string::npos)
        << j;
    EXPECT_NE(j.find("\"name\":\"present_temperature\",\"value\":31"), std::string::npos) << j;
}

TEST(Dxl2Text, SyncReadRepliesEachNamed) {
    const uint8_t ids[] = {1, 2};
    const auto s = print({dxl2::sync_read(132, 4, ids), dxl2::status(1, 0, dxl2::value_bytes(0, 4)),
                          dxl2::status(2, 0, dxl2::value_bytes(4095, 4))});
    EXPECT_NE(s.find("id=1 error=none present_position=0 (0.0 deg)"), std::string::npos) << s;
    // 4095 x 0.088 = 360.36 deg.
    EXPECT_NE(s.find("id=2 error=none present_position=4095 (360.4 deg)"), std::string::npos) << s;
}

TEST(Dxl2Text, UpkeepOptionsAndBulkWrite) {
    const auto s = print({dxl2::factory_reset(1, dxl2::FactoryResetOption::except_id_and_baud),
                          dxl2::control_table_backup(1, dxl2::BackupOperation::restore), dxl2::clear_multi_turn(2),
                          dxl2::bulk_write(std::vector<dxl2::BulkWriteEntry>{{1, 116, dxl2::value_bytes(100, 4)}})});
    EXPECT_NE(s.find("dxl2 factory_reset id=1 except_id_and_baud"), std::string::npos) << s;
    EXPECT_NE(s.find("dxl2 control_table_backup id=1 restore"), std::string::npos) << s;
    EXPECT_NE(s.find("dxl2 clear id=2 multi_turn"), std::string::npos) << s;
    // 100 x 0.088 = 8.8 deg.
    EXPECT_NE(s.find("dxl2 bulk_write id=254 1:goal_position=100 (8.8 deg)"), std::string::npos) << s;
}

// A WRITE whose data holds FF FF FD is sent stuffed (FF FF FD FD); the text shows the data as
// written: FF FF FD 00 at goal_position (116) is 0x00FDFFFF = 16646143, x 0.088 deg =
// 1464860.584 deg, 1464860.6 with one decimal.
TEST(Dxl2Text, StuffedWriteShowsTheUnstuffedValue) {
    const Bytes w = dxl2::write(1, 116, Bytes{0xFF, 0xFF, 0xFD, 0x00});
    ASSERT_EQ(w.size(), 17u);  // header 4, id, LEN 2, INST, ADDR 2, data 4, the stuffed FD, CRC 2
    EXPECT_EQ(print({w}), "@0 > dxl2 write id=1 goal_position=16646143 (1464860.6 deg) checksum=ok\n");
}

// A signed register's negative value and its physical value: present_current 0xFFFD = -3,
// x 2.69 mA = -8.07 mA (JSON -8.070).
TEST(Dxl2Text, NegativeValues) {
    const auto s = print({dxl2::read(1, 126, 2), dxl2::status(1, 0, dxl2::value_bytes(0xFFFD, 2))});
    EXPECT_NE(s.find("present_current=-3 (-8.1 mA)"), std::string::npos) << s;
    const auto j = print({dxl2::read(1, 126, 2), dxl2::status(1, 0, dxl2::value_bytes(0xFFFD, 2))}, true, true);
    EXPECT_NE(j.find("{\"address\":126,\"name\":\"present_current\",\"value\":-3,\"physical\":-8.070,\"unit\":\"mA\"}"),
              std::string::npos)
        << j;
}

// Combined replies whose size does not fit the FAST read before it are shown as bytes: two
// slots of 4 asked for, one sent.
TEST(Dxl2Text, FastReplyOfTheWrongSizeAsBytes) {
    const uint8_t ids[] = {1, 2};
    const Bytes reply = dxl2::fast_read_reply(std::vector<dxl2::Reply>{{1, 0, dxl2::value_bytes(7, 4)}});
    const auto s = print({dxl2::sync_read(132, 4, ids, true), reply});
    EXPECT_NE(s.find("< dxl2 fast_read_reply id=254 (no fast read before it) params=00 01 07 00 00 00 checksum=ok"),
              std::string::npos)
        << s;
    // A SYNC_READ (not FAST) of one servo before it: the size fits, but no combined reply was asked for.
    const uint8_t one[] = {1};
    const auto t = print({dxl2::sync_read(132, 4, one), reply});
    EXPECT_NE(t.find("< dxl2 fast_read_reply id=254 (no fast read before it) params=00 01 07 00 00 00 checksum=ok"),
              std::string::npos)
        << t;
}
