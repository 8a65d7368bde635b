// Packets as text (packet_text.hpp): hand-worked packets, checksums summed by hand, and the
// RX-64 e-manual's units (position 300/1023 deg per unit, speed 0.111 rpm per unit, voltage
// 0.1 V per unit); the DC protocol's 0.5 deg per unit from position 360 (docs/dc-protocol.md).
#include <gtest/gtest.h>

#include <vector>

#include "arm/protocol/packet_text.hpp"
#include "protocol/print_frames.hpp"

using namespace arm;
using text::Direction;

namespace {

// One conversation through one printer, each packet a frame of its own; the lines joined.
std::string print(const std::vector<std::vector<uint8_t>>& packets, bool fast = true,
                  bool json = false) {
    text::Options o;
    o.fast = fast;
    o.json = json;
    return test::print_frames(packets, o, stream::Protocols::both);
}

// READ id 1 present_position (36 = 0x24), 2 bytes: 01+04+02+24+02 = 0x2D, checksum ~0x2D = D2.
const std::vector<uint8_t> kReadPosition = {0xFF, 0xFF, 0x01, 0x04, 0x02, 0x24, 0x02, 0xD2};
// Its reply: 512 = 0x0200 (00 02 little-endian); 01+04+00+00+02 = 0x07, checksum F8.
const std::vector<uint8_t> kPosition512 = {0xFF, 0xFF, 0x01, 0x04, 0x00, 0x00, 0x02, 0xF8};

}  // namespace

TEST(PacketText, ReadAndItsReplyNameTheRegisterAndItsDegrees) {
    // 512 units x 300/1023 deg = 150.146 deg.
    EXPECT_EQ(print({kReadPosition, kPosition512}),
              "@0 > dxl read id=1 address=36 (present_position) length=2 checksum=ok\n"
              "@8 < dxl status id=1 error=none present_position=512 (150.1 deg) checksum=ok\n");
}

TEST(PacketText, FastAndGeneralPathsWriteTheSameCharacters) {
    EXPECT_EQ(print({kReadPosition, kPosition512}, true), print({kReadPosition, kPosition512}, false));
}

TEST(PacketText, StatusErrorBitsByName) {
    // ERR 0x22 = angle limit (bit 1) + overload (bit 5); 01+02+22 = 0x25, checksum DA.
    const std::vector<uint8_t> status = {0xFF, 0xFF, 0x01, 0x02, 0x22, 0xDA};
    EXPECT_EQ(print({status}), "@0 < dxl status id=1 error=angle_limit|overload checksum=ok\n");
    EXPECT_EQ(print({status}, false), print({status}, true));
}

TEST(PacketText, WriteOfMovingSpeedInRpmAndZeroAsFullSpeed) {
    // WRITE id 1 moving_speed (32 = 0x20) = 300 (2C 01): 300 x 0.111 = 33.3 rpm.
    // 01+05+03+20+2C+01 = 0x56, checksum A9.
    const std::vector<uint8_t> speed300 = {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x20, 0x2C, 0x01, 0xA9};
    EXPECT_EQ(print({speed300}), "@0 > dxl write id=1 moving_speed=300 (33.3 rpm) checksum=ok\n");
    // moving_speed 0: no speed control, the motor's full speed (e-manual). 01+05+03+20 = 0x29.
    const std::vector<uint8_t> speed0 = {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x20, 0x00, 0x00, 0xD6};
    EXPECT_EQ(print({speed0}), "@0 > dxl write id=1 moving_speed=0 (full speed) checksum=ok\n");
}

TEST(PacketText, VoltageInTenthsOfAVolt) {
    // READ id 2 present_voltage (42 = 0x2A), 1 byte: 02+04+02+2A+01 = 0x33, checksum CC.
    const std::vector<uint8_t> read = {0xFF, 0xFF, 0x02, 0x04, 0x02, 0x2A, 0x01, 0xCC};
    // Reply 120 = 0x78 -> 12.0 V: 02+03+00+78 = 0x7D, checksum 82.
    const std::vector<uint8_t> reply = {0xFF, 0xFF, 0x02, 0x03, 0x00, 0x78, 0x82};
    EXPECT_EQ(print({read, reply}),
              "@0 > dxl read id=2 address=42 (present_voltage) length=1 checksum=ok\n"
              "@8 < dxl status id=2 error=none present_voltage=120 (12.0 V) checksum=ok\n");
}

TEST(PacketText, StatusNotAnsweringAReadShowsRawParameters) {
    // A 2-byte status with no READ before it: 01+04+00+00+02 -> F8 as above.
    EXPECT_EQ(print({kPosition512}), "@0 < dxl status id=1 error=none params=00 02 checksum=ok\n");
}

TEST(PacketText, DcJointWriteAndStatusInHalfDegrees) {
    // DC joint WRITE id 3, EN 1, SPEED 64, POS 360 (68 01) = the joint zero, +0.0 deg.
    // 03+06+00+01+40+68+01 = 0xB3, checksum 4C.
    const std::vector<uint8_t> write = {0xFF, 0xFF, 0x03, 0x06, 0x00, 0x01, 0x40, 0x68, 0x01, 0x4C};
    // DC status id 3, ERR 0x20 (motor disabled), POS 720 (D0 02) = (720 - 360) x 0.5 = +180.0 deg.
    // 03+04+20+D0+02 = 0xF9, checksum 06.
    const std::vector<uint8_t> status = {0xFF, 0xFF, 0x03, 0x04, 0x20, 0xD0, 0x02, 0x06};
    const std::string expected =
        "@0 > dc joint_write id=3 en=1 speed=64 position=360 (+0.0 deg) checksum=ok\n"
        "@10 < dc status id=3 error=motor_disabled position=720 (+180.0 deg) checksum=ok\n";
    EXPECT_EQ(print({write, status}), expected);
    EXPECT_EQ(print({write, status}, false), expected);
}

TEST(PacketText, DcArmPacketEntries) {
    // 05 ARM=1 N=2 {1 WRITE EN 1 SPEED 10 POS 0 = -180.0 deg} {2 READ 0 0 0 0}:
    // 01+02 + 01+00+01+0A+00+00 + 02+01+00+00+00+00 = 0x12, checksum ED.
    const std::vector<uint8_t> arm = {0x05, 0x01, 0x02, 0x01, 0x00, 0x01, 0x0A, 0x00, 0x00,
                                      0x02, 0x01, 0x00, 0x00, 0x00, 0x00, 0xED};
    const std::string expected =
        "@0 > dc arm arm=1 n=2 [id=1 write en=1 speed=10 position=0 (-180.0 deg)] [id=2 read] "
        "checksum=ok\n";
    EXPECT_EQ(print({arm}), expected);
    EXPECT_EQ(print({arm}, false), expected);
}

TEST(PacketText, JsonStatusNamesItsErrorBits) {
    const std::vector<uint8_t> status = {0xFF, 0xFF, 0x01, 0x02, 0x22, 0xDA};
    const std::string json = print({status}, true, true);
    EXPECT_NE(json.find("\"error\":34,\"error_names\":\"angle_limit|overload\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"checksum\":\"ok\""), std::string::npos) << json;
}
