// A hand moving limp simulated servos (sim/hand.hpp): the path's interpolation worked by hand,
// a 1.0 and a 2.0 servo following it only while their torque is off, and the refusals of
// attach_hands.
#include <gtest/gtest.h>

#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/dxl2_servo.hpp"
#include "arm/sim/rx64.hpp"
#include "arm/sim/servo_bus.hpp"

namespace arm::sim {
namespace {

constexpr Nanos kS = 1'000'000'000;

// Points at 1 s (100 units) and 3 s (300 units): at 2 s halfway, 100 + (2 - 1) / (3 - 1) x 200 =
// 200; 2.5 s: 100 + 0.75 x 200 = 250; before 1 s no hand; after 3 s the last point.
TEST(Hand, PathIsLinearBetweenPointsAndHeldAfterTheLast) {
    const HandPath p{{1 * kS, 100}, {3 * kS, 300}};
    EXPECT_FALSE(hand_position(p, kS / 2).has_value());
    EXPECT_DOUBLE_EQ(*hand_position(p, 1 * kS), 100);
    EXPECT_DOUBLE_EQ(*hand_position(p, 2 * kS), 200);
    EXPECT_DOUBLE_EQ(*hand_position(p, 5 * kS / 2), 250);
    EXPECT_DOUBLE_EQ(*hand_position(p, 9 * kS), 300);
    EXPECT_FALSE(hand_position({}, kS).has_value());
    // Two points at one time: the later one from then on.
    const HandPath jump{{1 * kS, 100}, {1 * kS, 400}};
    EXPECT_DOUBLE_EQ(*hand_position(jump, 2 * kS), 400);
}

// An RX-64 at 512, limp: the hand takes it to 200 by 2 s; its torque switched on (a WRITE of
// torque_enable, address 24 on the RX-64 page) it holds there while the path goes on to 300.
TEST(Hand, Protocol1ServoFollowsOnlyWhileLimp) {
    Rx64Servo s(1, 512, 1'000'000, false);
    s.set_hand({{1 * kS, 100}, {3 * kS, 300}});
    s.advance_to(kS / 2);
    EXPECT_DOUBLE_EQ(s.position(), 512) << "before the first point the hand has not taken it";
    s.advance_to(2 * kS);
    EXPECT_DOUBLE_EQ(s.position(), 200);
    const uint8_t on[] = {1};
    const auto torque = static_cast<uint8_t>(registry::find_servo("RX-64")->find("torque_enable")->address);
    s.execute(dxl::write(1, torque, on), 2 * kS);
    s.advance_to(3 * kS);
    // Torque on drives to goal_position, which power-on left at 512 (the hand does not write it),
    // at the no-load 64 rpm = 384 deg/s x 1023 / 300 units per deg = 1309 units/s: the 312 units
    // back take 0.24 s, so at 3 s it is at 512, not at the hand's 300.
    EXPECT_DOUBLE_EQ(s.position(), 512);
}

// An XM430-W350 at 2048, limp: at 2 s present_position reads the hand's 200.
TEST(Hand, Protocol2ServoFollowsOnlyWhileLimp) {
    const registry::ServoModel& m = *registry::find_servo("XM430-W350");
    Dxl2Servo s(m, 1, 1'000'000, 2048, false);
    s.set_hand({{1 * kS, 100}, {3 * kS, 300}});
    s.advance_to(2 * kS);
    EXPECT_EQ(s.value("present_position"), 200);
    // Torque on with goal_position written where the hand left it: the servo holds at 200
    // while the path goes on.
    const auto w = [&](const char* name, uint32_t v) {
        const registry::Register& r = *m.find(name);
        const auto req = dxl2::write(1, r.address, dxl2::value_bytes(v, r.size));
        for (auto b : req) s.on_byte(b, 2 * kS);
        s.take_tx(2 * kS);
    };
    w("goal_position", 200);
    w("torque_enable", 1);
    s.advance_to(3 * kS);
    EXPECT_EQ(s.value("present_position"), 200);
}

// The file's degrees through the registry unit: XM430-W350 0.088 deg per unit, so 90 deg is
// 90 / 0.088 = 1022.7 units (1023 read); -1 deg is outside present_position's range on an RX-64
// (0 to 1023 units); id 9 is on no bus; a point before its servo's previous one is refused.
TEST(Hand, AttachTurnsDegreesIntoUnitsAndRefusesWhatCannotBe) {
    BusOptions o;
    o.baud = 1'000'000;
    auto bus = make_servo_bus({{registry::find_servo("XM430-W350"), {1}, 0}, {registry::find_servo("RX-64"), {7}, 0}}, o);
    std::string error;
    ASSERT_TRUE(attach_hands(*bus, {{0, 1, 90, 1}}, error)) << error;
    bus->run_until(kS);
    auto* s = dynamic_cast<Dxl2Servo*>(&bus->device(0));
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->value("present_position"), 1023);
    EXPECT_FALSE(attach_hands(*bus, {{0, 7, -1, 4}}, error));
    EXPECT_NE(error.find("line 4: -1 deg is outside id 7"), std::string::npos) << error;
    EXPECT_FALSE(attach_hands(*bus, {{0, 9, 10, 2}}, error));
    EXPECT_NE(error.find("line 2: id 9 is no simulated Dynamixel servo"), std::string::npos) << error;
    EXPECT_FALSE(attach_hands(*bus, {{2 * kS, 1, 10, 1}, {1 * kS, 1, 20, 2}}, error));
    EXPECT_NE(error.find("line 2: t 1 s is before id 1's previous point"), std::string::npos) << error;
}

}  // namespace
}  // namespace arm::sim
