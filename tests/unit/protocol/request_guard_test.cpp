// The request guard on the ai-arm (servos 2 and 3 in tandem on the shoulder, mirrored): tandem
// pairs, writes of part of a register, the angle limits, the registers that address a servo.
// Raw values by hand: raw = 512 + direction × 1023/300 × deg, so 75.073 deg is 768 on servo 2
// (direction +1) and 256 on servo 3 (direction -1).
#include <gtest/gtest.h>

#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/request_guard.hpp"

namespace arm::motion {
namespace {

using Bytes = std::vector<uint8_t>;
namespace a = dxl::addr;

const Model& ai() {
    static const Model m = *builtin_model("ai-arm");
    return m;
}

Bytes word(int v) { return {uint8_t(v & 0xFF), uint8_t(v >> 8)}; }

Bytes sync_goals(int raw2, int raw3, uint8_t address = a::goal_position) {
    const dxl::SyncWriteEntry e[] = {{2, word(raw2)}, {3, word(raw3)}};
    return dxl::sync_write(address, 2, e);
}

bool refused(const RequestGuard& g, const Bytes& p) { return !g.check(p).empty(); }

TEST(RequestGuard, OneServoOfATandemPairIsNotDrivenAlone) {
    RequestGuard g(ai());
    // The packet: servo 2 to 75 deg, servo 3 left where it is.
    const Bytes alone = {0xff, 0xff, 0x02, 0x05, 0x03, 0x1e, 0x00, 0x03, 0xd4};
    const std::string why = g.check(alone);
    EXPECT_NE(why.find("tandem servos 2 and 3"), std::string::npos) << why;
    // Both in one SYNC_WRITE, agreeing: sent; then servo 2 alone to the goal servo 3 already has is
    // fine, to another is not.
    ASSERT_EQ(g.check(sync_goals(768, 256)), "");
    g.sent(sync_goals(768, 256), SendOutcome::unconfirmed);
    EXPECT_EQ(g.check(alone), "") << "servo 3 already holds 75.073 deg";
    const Bytes apart = dxl::write(2, a::goal_position, word(700));
    EXPECT_NE(g.check(apart).find("disagree"), std::string::npos) << g.check(apart);
    // A broadcast WRITE gives both the same raw value: mirrored servos then disagree (but 512, the
    // joint zero of both, agrees).
    EXPECT_TRUE(refused(g, dxl::write(dxl::kBroadcastId, a::goal_position, word(600))));
    EXPECT_EQ(g.check(dxl::write(dxl::kBroadcastId, a::goal_position, word(512))), "");
}

TEST(RequestGuard, RegisteredWritesAreCheckedAtTheirAction) {
    RequestGuard g(ai());
    const Bytes reg2 = dxl::reg_write(2, a::goal_position, word(768));
    ASSERT_EQ(g.check(reg2), "") << "a REG_WRITE moves nothing yet";
    g.sent(reg2, SendOutcome::confirmed);
    EXPECT_NE(g.check(dxl::action()).find("tandem servos 2 and 3"), std::string::npos) << g.check(dxl::action());
    EXPECT_TRUE(refused(g, dxl::action(2)));
    const Bytes reg3 = dxl::reg_write(3, a::goal_position, word(256));
    g.sent(reg3, SendOutcome::confirmed);
    EXPECT_EQ(g.check(dxl::action()), "") << "both registered, agreeing";
    g.sent(dxl::reg_write(3, a::goal_position, word(300)), SendOutcome::confirmed);
    EXPECT_TRUE(refused(g, dxl::action())) << "servo 3's registered goal replaced by one that disagrees";
    // A REG_WRITE that failed leaves the servo's registered write unknown: its ACTION is refused.
    g.sent(dxl::reg_write(5, a::led, Bytes{1}), SendOutcome::failed);
    EXPECT_NE(g.check(dxl::action(5)).find("not known"), std::string::npos);
}

TEST(RequestGuard, MovingSpeedsOfATandemPairStayEqual) {
    RequestGuard g(ai());
    EXPECT_TRUE(refused(g, sync_goals(100, 200, a::moving_speed)));
    ASSERT_EQ(g.check(sync_goals(100, 100, a::moving_speed)), "");
    g.sent(sync_goals(100, 100, a::moving_speed), SendOutcome::unconfirmed);
    EXPECT_EQ(g.check(dxl::write(3, a::moving_speed, word(100))), "");
    EXPECT_NE(g.check(dxl::write(3, a::moving_speed, word(50))).find("different moving speeds"), std::string::npos);
}

// A write of one byte of goal_position (address 31: the high byte) leaves a value made of it and
// the servo's low byte: refused while that byte is unknown, checked on the value once known.
TEST(RequestGuard, APartialWriteIsCheckedOnTheValueItLeaves) {
    RequestGuard g(ai());
    const Bytes high3 = dxl::write(1, 31, Bytes{0x03});
    EXPECT_NE(g.check(high3).find("whose other byte is not known"), std::string::npos) << g.check(high3);
    // A READ of goal_position answered with 0x01FF (511) makes the low byte known: 0x03FF = 1023
    // is joint 1 at 149.9 deg, outside its ±149; 0x02FF = 767 at 74.8 deg is inside.
    const Bytes read = dxl::read(1, a::goal_position, 2);
    g.read_reply(read, dxl::status(1, 0, word(0x01FF)));
    EXPECT_NE(g.check(high3).find("outside its limits"), std::string::npos) << g.check(high3);
    EXPECT_EQ(g.check(dxl::write(1, 31, Bytes{0x02})), "");
    EXPECT_TRUE(refused(g, dxl::write(1, 31, Bytes{0x04}))) << "0x04FF is outside 0..1023";
    // The low byte alone over a known high byte: 0x0200 | 0x10 = 528, inside.
    EXPECT_EQ(g.check(dxl::write(1, 30, Bytes{0x10})), "");
    // A write nobody confirmed to have been taken makes what it wrote unknown again.
    g.sent(dxl::write(1, a::goal_position, word(600)), SendOutcome::failed);
    EXPECT_TRUE(refused(g, dxl::write(1, 31, Bytes{0x02})));
    // A whole-register write needs no byte known, and a write that covers goal_position's high
    // byte and moving_speed's low byte composes both.
    EXPECT_EQ(g.check(dxl::write(1, a::goal_position, word(600))), "");
    EXPECT_TRUE(refused(g, dxl::write(1, 31, Bytes{0x02, 0x10})));
}

TEST(RequestGuard, AngleLimitsKeepCoveringTheJointLimits) {
    RequestGuard g(ai());
    // Joint 1 at ±149 deg: raw 3.92..1020.08, so goals 4..1020 are inside; the angle limits
    // must let all of them through.
    EXPECT_EQ(g.check(dxl::write(1, a::cw_angle_limit, word(4))), "");
    EXPECT_TRUE(refused(g, dxl::write(1, a::cw_angle_limit, word(5))));
    EXPECT_EQ(g.check(dxl::write(1, a::ccw_angle_limit, word(1020))), "");
    EXPECT_TRUE(refused(g, dxl::write(1, a::ccw_angle_limit, word(1019))));
    const std::string wheel = g.check(dxl::write(1, a::cw_angle_limit, Bytes{0, 0, 0, 0}));
    EXPECT_NE(wheel.find("wheel mode"), std::string::npos) << wheel;
}

TEST(RequestGuard, ServosStayAddressable) {
    RequestGuard g(ai());
    EXPECT_NE(g.check(dxl::write(3, a::id, Bytes{9})).find("leave the model's bus"), std::string::npos);
    EXPECT_TRUE(refused(g, dxl::write(3, a::baud_rate, Bytes{34})));
    EXPECT_NE(g.check(dxl::reset(3)).find("RESET"), std::string::npos);
    EXPECT_TRUE(refused(g, dxl::reset(dxl::kBroadcastId)));
    // Writes the servo itself refuses are refused here too: read-only, out of range, reserved.
    EXPECT_TRUE(refused(g, dxl::write(1, a::present_position, word(0))));
    EXPECT_TRUE(refused(g, dxl::write(1, a::torque_enable, Bytes{2})));
    EXPECT_TRUE(refused(g, dxl::write(1, 10, Bytes{0})));
    // Everything else passes: an LED, a PING, a READ, a servo the model does not have.
    EXPECT_EQ(g.check(dxl::write(1, a::led, Bytes{1})), "");
    EXPECT_EQ(g.check(dxl::ping(3)), "");
    EXPECT_EQ(g.check(dxl::read(3, a::present_position, 2)), "");
}

}  // namespace
}  // namespace arm::motion
