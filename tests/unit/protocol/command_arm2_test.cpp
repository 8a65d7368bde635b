// Motion records on a Protocol 2.0 arm model (issue 15): tests/data/arm4-dxl2.toml, four
// XM430-W350 joints (ids 11-14) and an XM430-W350 gripper (id 15). Bytes worked by hand from the
// e-manual: docs/en/dxl/protocol2.md (packet layout, SYNC_WRITE, BULK_WRITE) and
// docs/en/dxl/x/xm430-w350.md (Goal Position(116), 4 bytes; Profile Velocity(112), 4 bytes,
// 0.229 rev/min). The CRC is the encoder's own (tested apart): here a decode checks it.
#include <gtest/gtest.h>

#include <random>

#include "arm/base/units.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/request_checks.hpp"

using namespace arm;
using motion::Command;

namespace {

const Model& arm2() {
    static const Model m = load_model_file(std::string(ARM_SOURCE_DIR) + "/tests/data/arm4-dxl2.toml");
    return m;
}

motion::Bytes encode_ok(const Model& m, std::string_view record) {
    Command c;
    EXPECT_FALSE(motion::parse_command(record, false, c, motion::record_shape(m))) << record;
    motion::Bytes out;
    auto e = motion::encode(m, c, out);
    EXPECT_FALSE(e) << record << ": " << e.value_or("");
    return out;
}

std::string encode_err(const Model& m, std::string_view record) {
    Command c;
    EXPECT_FALSE(motion::parse_command(record, false, c, motion::record_shape(m))) << record;
    motion::Bytes out;
    auto e = motion::encode(m, c, out);
    EXPECT_TRUE(e) << record;
    EXPECT_TRUE(out.empty());
    return e.value_or("");
}

// The packet without its CRC, after checking the CRC by decoding it.
motion::Bytes body(const motion::Bytes& p) {
    const auto r = dxl2::parse_packet(p);
    EXPECT_EQ(r.status, dxl2::ParseStatus::ok);
    EXPECT_EQ(r.frame.size, p.size());
    return motion::Bytes(p.begin(), p.end() - 2);
}

}  // namespace

TEST(Arm2Encode, MoveIsOneSyncWriteOfGoalPosition) {
    // Joint angle 0 is raw 2048 (zero_units) = 00 08 00 00. SYNC_WRITE: FF FF FD 00, id FE,
    // LEN = 1 (instruction) + 4 (address, length) + 4 x (1 + 4) + 2 (CRC) = 27 = 1B 00, 83,
    // address 116 = 74 00, length 4 = 04 00, then id and 4 bytes per servo.
    const motion::Bytes want = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x1B, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00,
                                0x0B, 0x00, 0x08, 0x00, 0x00, 0x0C, 0x00, 0x08, 0x00, 0x00,
                                0x0D, 0x00, 0x08, 0x00, 0x00, 0x0E, 0x00, 0x08, 0x00, 0x00};
    EXPECT_EQ(body(encode_ok(arm2(), "move 0 0 0 0")), want);
}

TEST(Arm2Encode, SpeedIsProfileVelocityBeforeTheGoal) {
    // speed=30 deg/s: 30 / (0.229 rev/min x 6 deg/s per rev/min) = 21.83 -> 22 = 16 00 00 00 at
    // 112; joint 1 at 90 deg: 2048 + 90 x 4096/360 = 3072 = 00 0C 00 00 at 116. One SYNC_WRITE
    // from 112 of 8 bytes: LEN = 1 + 4 + 4 x 9 + 2 = 43 = 2B 00.
    const motion::Bytes want = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x2B, 0x00, 0x83, 0x70, 0x00, 0x08, 0x00,
                                0x0B, 0x16, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x00, 0x00,
                                0x0C, 0x16, 0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x00,
                                0x0D, 0x16, 0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x00,
                                0x0E, 0x16, 0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x00};
    EXPECT_EQ(body(encode_ok(arm2(), "move 90 0 0 0 speed=30")), want);
    // A speed past the joint's limit (200 deg/s) and speed 0 (profile_velocity 0 = infinite) are refused.
    EXPECT_NE(encode_err(arm2(), "move 0 0 0 0 speed=201").find("above its limit 200.000 deg/s"), std::string::npos);
    EXPECT_NE(encode_err(arm2(), "move 0 0 0 0 speed=0").find("infinite velocity"), std::string::npos);
}

TEST(Arm2Encode, OneServoIsAWrite) {
    // joint 2 at -45 deg: 2048 - 512 = 1536 = 00 06 00 00, a WRITE (03) to id 12 at 116:
    // LEN = 1 + 2 + 4 + 2 = 9. gripper open (40 deg): 2048 + 455.1 -> 2503 = C7 09 00 00 to id 15.
    EXPECT_EQ(body(encode_ok(arm2(), "joint 2 -45")),
              (motion::Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x0C, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x06, 0x00, 0x00}));
    EXPECT_EQ(body(encode_ok(arm2(), "gripper open")),
              (motion::Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x0F, 0x09, 0x00, 0x03, 0x74, 0x00, 0xC7, 0x09, 0x00, 0x00}));
    EXPECT_NE(encode_err(arm2(), "joint 1 170").find("outside its limits -160.0..160.0"), std::string::npos);
}

TEST(Arm2Encode, ServosOfDifferentTablesMakeABulkWrite) {
    // Joint 4 an XL-320 (Goal Position(30), 2 bytes; 1023 units over 300 deg, 512 at 0): its
    // entry differs in address and size, so the move is a BULK_WRITE (93) of {id, address,
    // length, data} per servo: 3 x (1 + 2 + 2 + 4) + (1 + 2 + 2 + 2) = 34, LEN = 1 + 34 + 2 = 37.
    Model m = arm2();
    Actuator& a = m.joints[3].actuator;
    a.servo = "XL-320";
    a.units_per_degree = 3.41;
    a.zero_units = 512;
    a.raw_max = 1023;
    const motion::Bytes p = encode_ok(m, "move 0 0 0 10");
    // joint 4 at 10 deg: 512 + 34.1 -> 546 = 22 02.
    const motion::Bytes want = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x25, 0x00, 0x93,
                                0x0B, 0x74, 0x00, 0x04, 0x00, 0x00, 0x08, 0x00, 0x00,
                                0x0C, 0x74, 0x00, 0x04, 0x00, 0x00, 0x08, 0x00, 0x00,
                                0x0D, 0x74, 0x00, 0x04, 0x00, 0x00, 0x08, 0x00, 0x00,
                                0x0E, 0x1E, 0x00, 0x02, 0x00, 0x22, 0x02};
    EXPECT_EQ(body(p), want);
    const auto t = motion::targets_of_packet(m, p);
    ASSERT_TRUE(t.ok()) << t.error;
    ASSERT_TRUE(t.targets.q[3]);
    EXPECT_NEAR(rad_to_deg(*t.targets.q[3]), (546 - 512) / 3.41, 1e-9);
    ASSERT_TRUE(t.targets.q[0]);
    EXPECT_NEAR(*t.targets.q[0], 0, 1e-12);
}

// Property: encode then targets_of_packet is the identity to within half a raw unit (0.5 x
// 360/4096 deg), speeds to within half a profile_velocity unit, for random moves of every kind.
TEST(Arm2Encode, EncodeDecodeIdentity) {
    const Model& m = arm2();
    std::mt19937 rng(2020);
    std::uniform_real_distribution<double> u(0, 1);
    const double half_pos = deg_to_rad(0.5 * 360.0 / 4096) * 1.000001;
    const double half_speed = deg_to_rad(0.5 * 0.229 * 6) * 1.000001;
    for (int k = 0; k < 600; ++k) {
        Command c;
        c.kind = static_cast<motion::Kind>(k % 3);
        c.q.n = joint_count(m);
        for (int i = 0; i < joint_count(m); ++i)
            c.q[size_t(i)] = m.joints[size_t(i)].min + (m.joints[size_t(i)].max - m.joints[size_t(i)].min) * u(rng);
        c.joint = 1 + k % 4;
        c.angle = c.kind == motion::Kind::joint ? c.q[size_t(c.joint - 1)]
                                                : m.gripper.min + (m.gripper.max - m.gripper.min) * u(rng);
        if (k % 2) c.speed = deg_to_rad(5 + 190 * u(rng));
        motion::Bytes b;
        ASSERT_FALSE(motion::encode(m, c, b)) << motion::to_record(c, false);
        const auto t = motion::targets_of_packet(m, b);
        ASSERT_TRUE(t.ok()) << t.error;
        const auto check = [&](std::optional<double> got, double want, std::optional<double> speed) {
            ASSERT_TRUE(got);
            EXPECT_NEAR(*got, want, half_pos);
            if (c.speed) {
                ASSERT_TRUE(speed);
                EXPECT_NEAR(*speed, *c.speed, half_speed);
            }
        };
        if (c.kind == motion::Kind::move)
            for (int i = 0; i < joint_count(m); ++i) check(t.targets.q[size_t(i)], c.q[size_t(i)], t.targets.speed[size_t(i)]);
        else if (c.kind == motion::Kind::joint)
            check(t.targets.q[size_t(c.joint - 1)], c.angle, t.targets.speed[size_t(c.joint - 1)]);
        else
            check(t.targets.gripper, c.angle, t.targets.gripper_speed);
    }
}

TEST(Arm2Encode, RawCommandsUseEachIdsServo) {
    // read 11 present_position: XM430-W350 Present Position(132), 4 bytes: READ (02) at 84 00,
    // length 04 00, LEN = 1 + 4 + 2 = 7.
    EXPECT_EQ(body(encode_ok(arm2(), "read 11 present_position")),
              (motion::Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x0B, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00}));
    // torque all on: a broadcast WRITE of Torque Enable(64) = 1.
    EXPECT_EQ(body(encode_ok(arm2(), "torque all on")),
              (motion::Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x06, 0x00, 0x03, 0x40, 0x00, 0x01}));
    EXPECT_NE(encode_err(arm2(), "read 20 present_position").find("id 20 is no servo of model arm4-dxl2"),
              std::string::npos);
    // A raw goal outside joint 1's limits (-160..160 deg = raw 227.6..3868.4): 4000 is
    // (4000 - 2048) / (4096 / 360) = 171.5625 deg.
    EXPECT_NE(encode_err(arm2(), "write 11 goal_position 4000").find("joint 1 (joint1) = 171.562 deg is outside"),
              std::string::npos);
    EXPECT_NE(encode_err(arm2(), "gripper 10 arm=left").find("arm= applies"), std::string::npos);
}

TEST(Arm2Targets, GuardSeesAWriteOutsideTheLimits) {
    const std::uint8_t data[] = {0xA0, 0x0F, 0x00, 0x00};  // 4000
    const motion::Bytes p = dxl2::write(11, 116, data);
    const auto t = motion::targets_of_packet(arm2(), p);
    ASSERT_TRUE(t.ok()) << t.error;
    ASSERT_TRUE(t.targets.q[0]);
    EXPECT_NEAR(rad_to_deg(*t.targets.q[0]), 171.5625, 1e-9);
    EXPECT_NE(motion::limit_violation(arm2(), t.targets).find("joint 1 (joint1) goal 171.562 deg is outside its limits"),
              std::string::npos);
    // A broadcast WRITE of goal_position sets every servo (four joints and the gripper).
    const std::uint8_t mid[] = {0x00, 0x08, 0x00, 0x00};
    const auto all = motion::targets_of_packet(arm2(), dxl2::write(dxl2::kBroadcastId, 116, mid));
    ASSERT_TRUE(all.ok());
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(all.targets.q[size_t(i)]) << i;
    EXPECT_TRUE(all.targets.gripper);
    // A 1.0 packet is no request of this model's protocol.
    EXPECT_FALSE(motion::targets_of_packet(arm2(), motion::Bytes{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}).ok());
}
