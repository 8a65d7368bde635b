// --teach's end (monitor/torque.hpp, goal_range.hpp) on simulated servos: a goal the hand took
// past the servo's limits is clamped into them (and said), so that the torque goes back on; a
// servo in a mode where goal_position means nothing is refused before anything is switched; a
// start that fails part-way switches back on what it switched off.
#include <gtest/gtest.h>

#include "arm/monitor/monitor.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/dxl1_servo.hpp"
#include "arm/sim/dxl2_servo.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"

namespace arm::monitor {
namespace {

constexpr Nanos kMs = 1'000'000;
const setup::LinkOptions kLink{0, 1, false};

const registry::ServoModel& servo_model(std::string_view name) { return *registry::find_servo(name); }

// One servo of `model` at `id` on a fresh simulated bus, with its port.
struct OneServo {
    std::unique_ptr<sim::Bus> bus;
    std::unique_ptr<Transport> port;
    JointSource src;
    OneServo(std::string_view model, int id) {
        sim::BusOptions bo;
        bo.baud = 1'000'000;
        bus = sim::make_servo_bus({{&servo_model(model), {id}, 0}}, bo);
        port = sim_transport(*bus, "sim");
        src = servo_joints({{&servo_model(model), id}}, 1'000'000);
    }
    // Writes a register by name, as arm-servo does (torque off, so the EEPROM is open).
    void set(const char* name, int64_t value) {
        setup::Session session(*port, src.all[0], kLink);
        const setup::Outcome o = session.write(*src.all[0].model->find(name), value, false);
        ASSERT_TRUE(o.ok()) << name << ": " << o.message;
    }
};

// XM430-W350 in position mode, max_position_limit 3000: the hand takes it to 3409 (300 deg /
// 0.088 deg per unit = 3409.09, the hand's nearest unit). Back on, the goal is clamped to 3000
// (min_position_limit 0 ~ max_position_limit 3000) and the torque is on; unclamped, the write of
// 3409 gets the data limit error and the torque stays off.
TEST(Torque, AGoalPastThePositionLimitIsClampedIntoIt) {
    OneServo x("XM430-W350", 1);
    x.set("max_position_limit", 3000);
    auto* servo = dynamic_cast<sim::Dxl2Servo*>(&x.bus->device(0));
    ASSERT_NE(servo, nullptr);
    servo->set_hand({{x.bus->now(), 3409}});
    x.port->pause(10 * kMs);
    ASSERT_EQ(servo->value("present_position"), 3409);
    const Held held = hold_where_they_are(*x.port, x.src.all, kLink);
    ASSERT_TRUE(held.outcome.ok()) << held.outcome.message;
    EXPECT_EQ(servo->value("torque_enable"), 1);
    ASSERT_EQ(held.clamped.size(), 1u);
    EXPECT_EQ(held.clamped[0].id, 1);
    EXPECT_EQ(held.clamped[0].from, 3409);
    EXPECT_EQ(held.clamped[0].to, 3000);
    EXPECT_EQ(held.clamped[0].lo, 0);
    EXPECT_EQ(held.clamped[0].hi, 3000);
    // Below min_position_limit 1000: raw 500 is clamped up to 1000.
    x.set("torque_enable", 0);
    x.set("min_position_limit", 1000);
    servo->set_hand({{x.bus->now(), 500}});
    x.port->pause(10 * kMs);
    const Held low = hold_where_they_are(*x.port, x.src.all, kLink);
    ASSERT_TRUE(low.outcome.ok()) << low.outcome.message;
    ASSERT_EQ(low.clamped.size(), 1u);
    EXPECT_EQ(low.clamped[0].from, 500);
    EXPECT_EQ(low.clamped[0].to, 1000);
    // Inside the limits nothing is clamped.
    x.set("torque_enable", 0);
    servo->set_hand({{x.bus->now(), 2000}});
    x.port->pause(10 * kMs);
    const Held inside = hold_where_they_are(*x.port, x.src.all, kLink);
    ASSERT_TRUE(inside.outcome.ok()) << inside.outcome.message;
    EXPECT_TRUE(inside.clamped.empty());
    EXPECT_EQ(servo->value("goal_position"), 2000);
}

// Extended position mode (4) has no position limits: goal_position's own -1,048,575 ~ 1,048,575
// (data/servos/XM430-W350.toml), so 3409 past max_position_limit 3000 is held as it is.
TEST(Torque, ExtendedPositionModeIsNotBoundByThePositionLimits) {
    OneServo x("XM430-W350", 1);
    x.set("max_position_limit", 3000);
    x.set("operating_mode", 4);
    auto* servo = dynamic_cast<sim::Dxl2Servo*>(&x.bus->device(0));
    servo->set_hand({{x.bus->now(), 3409}});
    x.port->pause(10 * kMs);
    const Held held = hold_where_they_are(*x.port, x.src.all, kLink);
    ASSERT_TRUE(held.outcome.ok()) << held.outcome.message;
    EXPECT_TRUE(held.clamped.empty());
    EXPECT_EQ(servo->value("goal_position"), 3409);
}

// RX-64 (Protocol 1.0) with cw_angle_limit 300: the hand takes it to 200; the goal is clamped
// to 300 (cw 300 ~ ccw 1023) and the servo, torque on, drives there (at its 1309 units/s the 100
// units take 76 ms: 500 ms is plenty). Unclamped, 200 gets the Angle Limit error.
TEST(Torque, AProtocol1GoalPastTheAngleLimitIsClampedIntoIt) {
    OneServo rx("RX-64", 7);
    rx.set("cw_angle_limit", 300);
    auto* servo = dynamic_cast<sim::Dxl1Servo*>(&rx.bus->device(0));
    ASSERT_NE(servo, nullptr);
    servo->set_hand({{rx.bus->now(), 200}});
    rx.port->pause(10 * kMs);
    const Held held = hold_where_they_are(*rx.port, rx.src.all, kLink);
    ASSERT_TRUE(held.outcome.ok()) << held.outcome.message;
    ASSERT_EQ(held.clamped.size(), 1u);
    EXPECT_EQ(held.clamped[0].from, 200);
    EXPECT_EQ(held.clamped[0].to, 300);
    EXPECT_EQ(held.clamped[0].bounds, "cw_angle_limit ~ ccw_angle_limit");
    rx.port->pause(500 * kMs);
    EXPECT_DOUBLE_EQ(servo->position(), 300);
}

// Velocity mode (operating_mode 1): goal_position does not hold the servo; refused, naming the
// mode, and nothing written (torque stays off). Wheel mode of a 1.0 servo (both angle limits 0)
// the same.
TEST(Torque, ANonPositionModeIsRefused) {
    OneServo x("XM430-W350", 1);
    x.set("operating_mode", 1);
    const setup::Outcome o = check_holdable(*x.port, x.src.all, kLink);
    EXPECT_EQ(o.status, setup::Status::refused);
    EXPECT_NE(o.message.find("id 1 is in velocity mode (operating_mode 1)"), std::string::npos) << o.message;
    const Held held = hold_where_they_are(*x.port, x.src.all, kLink);
    EXPECT_EQ(held.outcome.status, setup::Status::refused);
    EXPECT_EQ(dynamic_cast<sim::Dxl2Servo*>(&x.bus->device(0))->value("torque_enable"), 0);
    x.set("operating_mode", 3);
    EXPECT_TRUE(check_holdable(*x.port, x.src.all, kLink).ok());

    OneServo rx("RX-64", 7);
    rx.set("cw_angle_limit", 0);
    rx.set("ccw_angle_limit", 0);
    const setup::Outcome w = check_holdable(*rx.port, rx.src.all, kLink);
    EXPECT_EQ(w.status, setup::Status::refused);
    EXPECT_NE(w.message.find("wheel mode"), std::string::npos) << w.message;
}

// XL-320: wheel mode is control_mode 1 (docs/en/dxl/x/xl320.md, Control Mode (11); the
// registry's joint_control_mode 2), whatever its angle limits hold (here the factory 0 ~ 1023,
// which on a 1.0 servo would be joint mode): refused, and in joint mode held.
TEST(Torque, AnXl320InWheelModeIsRefused) {
    OneServo xl("XL-320", 1);
    xl.set("control_mode", 1);
    const setup::Outcome o = check_holdable(*xl.port, xl.src.all, kLink);
    EXPECT_EQ(o.status, setup::Status::refused);
    EXPECT_NE(o.message.find("id 1 is in wheel mode (control_mode 1)"), std::string::npos) << o.message;
    xl.set("control_mode", 2);
    EXPECT_TRUE(check_holdable(*xl.port, xl.src.all, kLink).ok());
}

// Limits the wrong way round (min_position_limit 3000 above max_position_limit 1000) hold no
// goal: refused before anything is switched, not clamped into an empty range.
TEST(Torque, LimitsTheWrongWayRoundAreRefused) {
    OneServo x("XM430-W350", 1);
    x.set("max_position_limit", 1000);
    x.set("min_position_limit", 3000);
    const setup::Outcome o = check_holdable(*x.port, x.src.all, kLink);
    EXPECT_EQ(o.status, setup::Status::refused);
    EXPECT_NE(o.message.find("3000 ~ 1000, an empty range"), std::string::npos) << o.message;
}

// MX-64 in multi-turn mode (both angle limits 4095): the goal's range is -28,672 ~ 28,672
// (data/servos/MX-64.toml's multi_turn), not the angle limits.
TEST(Torque, MultiTurnModeTakesTheMultiTurnGoalRange) {
    OneServo mx("MX-64", 3);
    mx.set("cw_angle_limit", 4095);
    mx.set("ccw_angle_limit", 4095);
    setup::Session session(*mx.port, mx.src.all[0], kLink);
    const GoalRange r = goal_range(session);
    ASSERT_TRUE(r.outcome.ok()) << r.outcome.message;
    EXPECT_EQ(r.lo, -28672);
    EXPECT_EQ(r.hi, 28672);
}


// A port onto the simulated bus on which servo `deaf` answers no WRITE (Protocol 2.0: FF FF FD
// 00, ID, LEN_L, LEN_H, INSTRUCTION 0x03; e-manual, protocol2.md): it passes check_holdable's
// reads and then fails torque_off part-way, as a servo that drops out after the first reads.
class DeafToWrites : public Transport {
public:
    DeafToWrites(std::unique_ptr<Transport> inner, int deaf) : inner_(std::move(inner)), deaf_(deaf) {}
    IoResult write(std::span<const std::uint8_t> bytes) override {
        const bool swallowed = bytes.size() > 7 && bytes[4] == deaf_ && bytes[7] == 0x03;
        if (swallowed) return {IoStatus::ok, bytes.size(), ""};
        return inner_->write(bytes);
    }
    IoResult read(std::span<std::uint8_t> buf, Nanos timeout_ns) override { return inner_->read(buf, timeout_ns); }
    IoResult discard_input() override { return inner_->discard_input(); }
    Nanos now() const override { return inner_->now(); }
    void pause(Nanos ns) override { inner_->pause(ns); }
    const std::string& name() const override { return inner_->name(); }
    int baud() const override { return inner_->baud(); }

private:
    std::unique_ptr<Transport> inner_;
    int deaf_;
};

// --teach's start on two XM430-W350, torque on, id 2 deaf to writes: torque_off switches id 1
// off and fails at id 2 (no reply); start_teaching then switches id 1 back on and says no_reply.
// A start that left id 1 limp would read torque_enable 0.
TEST(Torque, AFailedStartPutsTheTorqueBackOn) {
    sim::BusOptions bo;
    bo.baud = 1'000'000;
    auto bus = sim::make_servo_bus({{&servo_model("XM430-W350"), {1, 2}, 0}}, bo);
    const JointSource src = servo_joints({{&servo_model("XM430-W350"), 1}, {&servo_model("XM430-W350"), 2}}, 1'000'000);
    auto plain = sim_transport(*bus, "sim");
    ASSERT_TRUE(hold_where_they_are(*plain, src.all, kLink).outcome.ok());
    auto* one = dynamic_cast<sim::Dxl2Servo*>(&bus->device(0));
    ASSERT_EQ(one->value("torque_enable"), 1);
    DeafToWrites port(std::move(plain), 2);
    Held restored;
    const setup::Outcome o = start_teaching(port, src.all, kLink, restored);
    EXPECT_EQ(o.status, setup::Status::no_reply) << o.message;
    EXPECT_EQ(o.message.rfind("torque off: ", 0), 0u) << o.message;
    EXPECT_EQ(one->value("torque_enable"), 1);
    EXPECT_EQ(restored.outcome.status, setup::Status::no_reply) << "id 2 still answers no write";
    // A start that works leaves both limp.
    auto bus2 = sim::make_servo_bus({{&servo_model("XM430-W350"), {1, 2}, 0}}, bo);
    auto port2 = sim_transport(*bus2, "sim");
    ASSERT_TRUE(hold_where_they_are(*port2, src.all, kLink).outcome.ok());
    Held none;
    ASSERT_TRUE(start_teaching(*port2, src.all, kLink, none).ok());
    EXPECT_EQ(dynamic_cast<sim::Dxl2Servo*>(&bus2->device(0))->value("torque_enable"), 0);
    EXPECT_EQ(dynamic_cast<sim::Dxl2Servo*>(&bus2->device(1))->value("torque_enable"), 0);
}

}  // namespace
}  // namespace arm::monitor
