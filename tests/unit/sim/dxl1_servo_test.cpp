// The simulated Protocol 1.0 servo of every 1.0 model of the registry, against facts of the
// ROBOTIS e-manual typed in here by hand (model numbers, no-load speeds, the Moving Speed page's
// example), not read back from the registry the servo is built from.
#include <gtest/gtest.h>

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
// (bit 3); a goal beyond the angle limits: the angle limit error (bit 1). MX-28 joint mode: goal
// 0 ~ 4,095 within CW/CCW Angle Limit (0 and 4,095 at the factory), so 4,096 gets bit 1, and the
// register's multi-turn range ends at 28,672, so 28,673 gets bit 3. The AX-12A's table ends with
// Punch (48, 2 bytes).
TEST(Dxl1Servo, WritesOutsideTheTableAreRefused) {
    Dxl1Servo mx = servo("MX-28", 0);
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {30, 0x00, 0x10}))[4], 0x02);
    EXPECT_EQ(reg16(mx, 30), 0) << "the goal is not taken";
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {30, 0x01, 0x70}))[4], 0x08);
    EXPECT_EQ(ask(mx, hand_packet(1, 0x03, {36, 0, 0}))[4], 0x08) << "present position is read-only";
    Dxl1Servo ax = servo("AX-12A", 0);
    EXPECT_EQ(ask(ax, hand_packet(1, 0x03, {50, 1}))[4], 0x08);
    EXPECT_EQ(ask(ax, hand_packet(1, 0x02, {49, 2}))[4], 0x08) << "a read past address 49";
}

// A mixed line: an AX-12A and an XM430-W350 both at id 1 each answer only their own protocol.
TEST(Dxl1Servo, OnAMixedBusEachAnswersOnlyItsProtocol) {
    std::string error;
    const auto groups = parse_servo_list("AX-12A:1,XM430-W350:1", error);
    ASSERT_EQ(groups.size(), 2u) << error;
    BusOptions o;
    o.baud = 1'000'000;
    auto bus = make_servo_bus(groups, o);
    const auto round_trip = [&](const Bytes& request) {
        const Nanos t = bus->now();
        bus->host_send(request, t);
        bus->run_until(t + 50'000'000);
        Bytes got;
        bus->take_host_rx(bus->now(), got);
        return got;
    };
    EXPECT_EQ(round_trip(hand_packet(1, 0x01, {})), (Bytes{0xFF, 0xFF, 1, 2, 0, 0xFC}));
    const auto r = dxl2::parse_packet(round_trip(dxl2::ping(1)));
    ASSERT_EQ(r.status, dxl2::ParseStatus::ok);
    // XM430-W350's model number 1,020 (0x03FC), little-endian after the error byte.
    EXPECT_EQ(r.frame.params[1] | (r.frame.params[2] << 8), 1020);
    EXPECT_EQ(r.frame.size, 14u) << "one PING status, not two";
}

TEST(Dxl1Servo, EveryRegistryModelIsSimulated) {
    for (const auto& m : registry::servo_models()) EXPECT_TRUE(servo_simulated(m)) << m.name;
}

}  // namespace
}  // namespace arm::sim
