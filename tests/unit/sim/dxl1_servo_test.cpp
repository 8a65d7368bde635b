// The simulated Protocol 1.0 servo of every 1.0 model of the registry, against facts of the
// ROBOTIS e-manual typed in here by hand (model numbers, no-load speeds, the Moving Speed page's
// example), not read back from the registry the servo is built from.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/bus.hpp"
#include "arm/sim/dxl1_servo.hpp"
#include "arm/sim/servo_bus.hpp"
#include "sim/hand_packet.hpp"

namespace arm::sim {
namespace {

Dxl1Servo servo(const char* model, int position, uint8_t id = 1) {
    return Dxl1Servo(*registry::find_servo(model), id, position, 1'000'000, false);
}

// A simulated line at 1 Mbps of the servos `list` names (arm-bus-sim --servos syntax), and one
// request's round trip on it: everything the servos answer within 50 ms.
class Line {
public:
    explicit Line(const char* list) {
        std::string error;
        const auto groups = parse_servo_list(list, error);
        EXPECT_TRUE(error.empty()) << error;
        BusOptions o;
        o.baud = 1'000'000;
        bus_ = make_servo_bus(groups, o);
    }
    Bytes round_trip(const Bytes& request) {
        const Nanos t = bus_->now();
        bus_->host_send(request, t);
        bus_->run_until(t + 50'000'000);
        Bytes got;
        bus_->take_host_rx(bus_->now(), got);
        return got;
    }

private:
    std::unique_ptr<Bus> bus_;
};

// Each model page's control table: Model Number (0), initial value.
TEST(Dxl1Servo, EveryModelAnswersPingAndReadsItsModelNumber) {
    const std::pair<const char*, int> models[] = {{"AX-12A", 12}, {"AX-18A", 18}, {"RX-24F", 24}, {"RX-28", 28},
                                                  {"RX-64", 64},  {"MX-28", 29},  {"MX-64", 310}, {"MX-106", 320}};
    for (const auto& [name, number] : models) {
        Dxl1Servo s = servo(name, 0, 9);
        EXPECT_EQ(ask(s, hand_packet(9, 0x01, {})), (Bytes{0xFF, 0xFF, 9, 2, 0, static_cast<uint8_t>(~(9 + 2))}))
            << name;
        const Bytes r = ask(s, hand_packet(9, 0x02, {0, 2}));
        ASSERT_EQ(r.size(), 8u) << name;
        EXPECT_EQ(r[5] | (r[6] << 8), number) << name;
        EXPECT_EQ(s.label(), std::string(name) + " id 9");
    }
}

// AX-12A: No Load Speed 59 rpm (at 12 V) = 354 deg/s; joint mode 1023 units over 300 deg. Moving
// speed 0 is "no speed control": 300 deg take 300 / 354 = 0.847 s.
TEST(Dxl1Servo, SpeedZeroTurnsAtTheModelsNoLoadSpeed) {
    Dxl1Servo s = servo("AX-12A", 0);
    ask(s, hand_packet(1, 0x03, {30, 0xFF, 0x03}));  // goal 1023: torque on
    s.advance_to(840'000'000);
    EXPECT_EQ(s.memory()[46], 1) << "still moving at 0.84 s";
    EXPECT_NEAR(s.position(), 354.0 * 0.84 * 1023.0 / 300.0, 1e-6);
    s.advance_to(850'000'000);
    EXPECT_EQ(reg16(s, 36), 1023);
    EXPECT_EQ(s.memory()[46], 0);
    EXPECT_EQ(s.memory()[42], 120) << "present voltage: the 12.0 V the speed is given at";
}

// MX-28 (1.0): 4095 units over 360 deg, No Load Speed 55 rpm at 12 V = 330 deg/s. Moving speed
// 1023 would be 116.62 rpm (the page's own figure) but "the rpm will not exceed the No Load
// Speed": 2047 units (179.96 deg) take 0.545 s either way.
TEST(Dxl1Servo, NoSpeedExceedsTheNoLoadSpeed) {
    Dxl1Servo s = servo("MX-28", 2048);
    ask(s, hand_packet(1, 0x03, {32, 0xFF, 0x03}));  // moving speed 1023
    ask(s, hand_packet(1, 0x03, {30, 0xFF, 0x0F}));  // goal 4095
    s.advance_to(500'000'000);
    EXPECT_NEAR(s.position(), 2048 + 330.0 * 0.5 * 4095.0 / 360.0, 1e-6);
    s.advance_to(550'000'000);
    EXPECT_EQ(reg16(s, 36), 4095);
}

// The Moving Speed page: "if it is set to 300, it is about 33.3 rpm" (0.111 rpm per unit), below
// the AX-18A's 97 rpm, so it is the speed: 199.8 deg/s, and Present Speed reads 300.
TEST(Dxl1Servo, MovingSpeedBelowTheNoLoadSpeedIsTheSpeed) {
    Dxl1Servo s = servo("AX-18A", 0);
    ask(s, hand_packet(1, 0x03, {32, 0x2C, 0x01}));  // 300
    ask(s, hand_packet(1, 0x03, {30, 0xFF, 0x03}));
    s.advance_to(1'000'000'000);
    EXPECT_NEAR(s.position(), 300 * 0.111 * 6.0 * 1.0 * 1023.0 / 300.0, 1e-6);
    EXPECT_EQ(reg16(s, 38), 300);
}

// Lock (47) written 1: the EEPROM area is refused with the range error (bit 3) until power-off,
// on every 1.0 model alike; the RAM area stays writable.
TEST(Dxl1Servo, LockKeepsTheEepromArea) {
    Dxl1Servo s = servo("RX-28", 512);
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {47, 1}))[4], 0);
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {11, 70}))[4], 0x08) << "temperature limit, EEPROM";
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {25, 1}))[4], 0) << "LED, RAM";
}

// Writes outside a register's range, to a read-only register or past the table: the range error
// (bit 3); a goal beyond the angle limits: the angle limit error (bit 1). MX-28 joint mode takes
// goals 0 ~ 4,095 ("0 to 4,095 (0xFFF) is available", control_table_mx_goal_position.md), so
// 4,096 and -1 are out of the range for use (bit 3); within it, a goal outside CW/CCW Angle Limit
// gets bit 1; the register's multi-turn range ends at 28,672, so 28,673 gets bit 3 in any mode.
// The AX-12A's table ends with Punch (48, 2 bytes).
TEST(Dxl1Servo, WritesOutsideTheTableAreRefused) {
    Dxl1Servo mx = servo("MX-28", 0);
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {30, 0x00, 0x10}))[4], 0x08) << "4,096: past joint mode's 0 ~ 4,095";
    EXPECT_EQ(reg16(mx, 30), 0) << "the goal is not taken";
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {30, 0xFF, 0xFF}))[4], 0x08) << "-1: below joint mode's 0";
    // Within 0 ~ 4,095 but below a CW Angle Limit of 1,000 (0x03E8): the angle limit error.
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {6, 0xE8, 0x03}))[4], 0);
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {30, 0xF4, 0x01}))[4], 0x02) << "goal 500";
    EXPECT_EQ(reg16(mx, 30), 0) << "the goal is not taken";
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {30, 0x01, 0x70}))[4], 0x08);
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {36, 0, 0}))[4], 0x08) << "present position is read-only";
    Dxl1Servo ax = servo("AX-12A", 0);
    EXPECT_EQ(ask(ax, hand_packet(1, 0x03, {50, 1}))[4], 0x08);
    EXPECT_EQ(ask(ax, hand_packet(1, 0x02, {49, 2}))[4], 0x08) << "a read past address 49";
}

// A mixed line: an AX-12A and an XM430-W350 both at id 1 each answer only their own protocol.
TEST(Dxl1Servo, OnAMixedBusEachAnswersOnlyItsProtocol) {
    Line line("AX-12A:1,XM430-W350:1");
    EXPECT_EQ(line.round_trip(hand_packet(1, 0x01, {})), (Bytes{0xFF, 0xFF, 1, 2, 0, 0xFC}));
    const auto r = dxl2::parse_packet(line.round_trip(dxl2::ping(1)));
    ASSERT_EQ(r.status, dxl2::ParseStatus::ok);
    // XM430-W350's model number 1,020 (0x03FC), little-endian after the error byte.
    EXPECT_EQ(r.frame.params[1] | (r.frame.params[2] << 8), 1020);
    EXPECT_EQ(r.frame.size, 14u) << "one PING status, not two";
}

// Multi-turn mode (MX-28: both angle limits 4,095; control_table_mx_angle_limit.md): a goal of
// 8,192 from 0 is two turns of 4,096 units. Moving speed 0 turns at the no-load speed, 55 rpm:
// two turns take 2 / 55 min = 120 / 55 s = 2.1818 s; at 1.0 s the shaft is at
// 55 / 60 rev/s x 4,096 units/rev x 1.0 s = 3,754.67 units.
TEST(Dxl1Servo, MultiTurnGoalIsReachedAfterTwoTurns) {
    Dxl1Servo s = servo("MX-28", 0);
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {6, 0xFF, 0x0F, 0xFF, 0x0F}))[4], 0) << "CW and CCW limits 4,095";
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {30, 0x00, 0x20}))[4], 0) << "goal 8,192 (0x2000)";
    s.advance_to(1'000'000'000);
    EXPECT_NEAR(s.position(), 55.0 / 60.0 * 4096.0 * 1.0, 1e-6);
    s.advance_to(2'170'000'000);
    EXPECT_EQ(s.memory()[46], 1) << "still moving at 2.17 s";
    EXPECT_LT(reg16(s, 36), 8192);
    s.advance_to(2'190'000'000);
    EXPECT_EQ(s.memory()[46], 0) << "arrived by 2.19 s";
    const Bytes r = ask(s, hand_packet(1, 0x02, {36, 2}), 2'190'000'000);
    ASSERT_EQ(r.size(), 8u);
    EXPECT_EQ(r[5] | (r[6] << 8), 8192) << "present position read back past one turn";
    // Beyond -28,672 ~ 28,672: the range error, the goal kept.
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {30, 0x01, 0x70}), 2'190'000'000)[4], 0x08) << "28,673";
    EXPECT_EQ(reg16(s, 30), 8192);
    // Back in joint mode (CCW limit 4,095, CW 0) goals above 4,095 are refused again.
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {6, 0, 0}), 2'190'000'000)[4], 0);
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {30, 0x00, 0x20}), 2'190'000'000)[4], 0x08) << "8,192 in joint mode";
}

// The e-manual's examples: "a Present position of 2,048 with an offset of 1,024 will return an
// adjusted Present position of 3,072" (control_table_multiturn_offset.md), and "a Real Position
// of 2048 with a Resolution Divider set as 4 and Multi-turn Offset as 1024" gives
// (2048 / 4) + 1024 = 1536 (control_table_resolution_divider.md, whose text prints 1535, an
// arithmetic slip: 512 + 1024 is 1536). Outside multi-turn mode both registers are ignored.
TEST(Dxl1Servo, MultiTurnOffsetAndResolutionDivider) {
    Dxl1Servo s = servo("MX-64", 2048);
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {20, 0x00, 0x04}))[4], 0) << "offset 1,024";
    EXPECT_EQ(reg16(s, 36), 2048) << "joint mode ignores the offset";
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {6, 0xFF, 0x0F, 0xFF, 0x0F}))[4], 0);
    EXPECT_EQ(reg16(s, 36), 3072);
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {22, 4}))[4], 0) << "divider 4";
    EXPECT_EQ(reg16(s, 36), 1536);
    // A goal in the same units: 1,536 + 512 is the real position 2,048 + 4 x 512 = 4,096.
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {30, 0x00, 0x08}))[4], 0) << "goal 2,048";
    s.advance_to(2'000'000'000);
    EXPECT_NEAR(s.position(), 4096.0, 1e-9);
    EXPECT_EQ(reg16(s, 36), 2048);
}

// The hand in multi-turn mode (hand.hpp: its points are Present Position values): MX-64 with
// Multi-turn Offset 1,024 and Resolution Divider 4 (the values of the e-manual's example on
// docs/en/dxl/mx/mx-64.md's include control_table_resolution_divider.md: Present Position =
// Real Position / Resolution Divider + Multi-turn Offset). A hand point of 2,560 is the real position (2,560 - 1,024) x 4 = 6,144, which reads
// back as 6,144 / 4 + 1,024 = 2,560; taken as a real position it would read 2,560 / 4 + 1,024 =
// 1,664. In joint mode the point is the real position itself: 1,000 reads 1,000.
TEST(Dxl1Servo, TheHandInMultiTurnModeGivesThePresentPosition) {
    Dxl1Servo s = servo("MX-64", 2048);
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {20, 0x00, 0x04}))[4], 0) << "offset 1,024";
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {22, 4}))[4], 0) << "divider 4";
    EXPECT_EQ(ask(s, hand_packet(1, 0x03, {6, 0xFF, 0x0F, 0xFF, 0x0F}))[4], 0) << "multi-turn mode";
    ASSERT_EQ(s.memory()[24], 0) << "torque off: the hand moves it";
    s.set_hand({{0, 2560}});
    s.advance_to(1'000'000);
    EXPECT_DOUBLE_EQ(s.position(), 6144.0);
    EXPECT_EQ(reg16(s, 36), 2560);
    Dxl1Servo joint = servo("MX-64", 2048);
    joint.set_hand({{0, 1000}});
    joint.advance_to(1'000'000);
    EXPECT_DOUBLE_EQ(joint.position(), 1000.0);
    EXPECT_EQ(reg16(joint, 36), 1000);
}

// BULK_READ, the e-manual's example request (docs/en/dxl/protocol1.md, Bulk Read): ID 1's Goal
// Position (30, 2 bytes), ID 2's Present Position (36, 2 bytes):
//   FF FF FE 09 92 00 02 01 1E 02 02 24 CKS, CKS = ~(FE+09+92+00+02+01+1E+02+02+24) = ~0x1E2 -> 0x1D.
// An MX-28 id 1 and an MX-64 id 2, both resting at their position_center 2,048 (0x0800), the
// goal set where the shaft is:
//   ID 1: FF FF 01 04 00 00 08 CKS, CKS = ~(01+04+00+00+08) = ~0x0D = 0xF2
//   ID 2: FF FF 02 04 00 00 08 CKS, CKS = ~(02+04+00+00+08) = ~0x0E = 0xF1
// in the order of the request, ID 2's after ID 1's; an AX-12A listed does not answer it.
TEST(Dxl1Servo, BulkReadIsAnsweredInTheOrderOfTheRequest) {
    Line line("MX-28:1,MX-64:2,AX-12A:3");
    const Bytes request = {0xFF, 0xFF, 0xFE, 0x09, 0x92, 0x00, 0x02, 0x01, 0x1E, 0x02, 0x02, 0x24, 0x1D};
    const Bytes one = {0xFF, 0xFF, 0x01, 0x04, 0x00, 0x00, 0x08, 0xF2};
    const Bytes two = {0xFF, 0xFF, 0x02, 0x04, 0x00, 0x00, 0x08, 0xF1};
    Bytes both = one;
    both.insert(both.end(), two.begin(), two.end());
    EXPECT_EQ(line.round_trip(request), both);
    // Listed the other way round, ID 2 answers first:
    //   FF FF FE 09 92 00 02 02 24 02 01 1E CKS, the same bytes summed: 0x1D.
    const Bytes reversed = {0xFF, 0xFF, 0xFE, 0x09, 0x92, 0x00, 0x02, 0x02, 0x24, 0x02, 0x01, 0x1E, 0x1D};
    Bytes other = two;
    other.insert(other.end(), one.begin(), one.end());
    EXPECT_EQ(line.round_trip(reversed), other);
    // ID 3 (AX-12A) first: it does not answer BULK_READ, so neither does ID 1 waiting for it.
    //   FF FF FE 09 92 00 02 03 24 02 01 1E CKS, FE+09+92+00+02+03+24+02+01+1E = 0x1E3 -> ~0xE3 = 0x1C.
    const Bytes ax_first = {0xFF, 0xFF, 0xFE, 0x09, 0x92, 0x00, 0x02, 0x03, 0x24, 0x02, 0x01, 0x1E, 0x1C};
    EXPECT_TRUE(line.round_trip(ax_first).empty());
    // And the next request is answered as usual (ID 1 gave up waiting): PING 1 = FF FF 01 02 01 FB.
    EXPECT_EQ(line.round_trip(hand_packet(1, 0x01, {})), (Bytes{0xFF, 0xFF, 1, 2, 0, 0xFC}));
}

TEST(Dxl1Servo, EveryRegistryModelIsSimulated) {
    for (const auto& m : registry::servo_models()) EXPECT_TRUE(servo_simulated(m)) << m.name;
}

}  // namespace
}  // namespace arm::sim
