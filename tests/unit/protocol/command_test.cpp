// Motion-command records and the model-aware encoder, with the inverse (targets_of_packet).
#include <gtest/gtest.h>

#include <random>

#include "arm/kinematics/fk.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"

using namespace arm;
using motion::Command;
using motion::Kind;

namespace {

Command parse_ok(std::string_view r, bool rad = false) {
    Command c;
    auto e = motion::parse_command(r, rad, c);
    EXPECT_FALSE(e) << r << ": " << e.value_or("");
    return c;
}

std::string parse_err(std::string_view r) {
    Command c;
    auto e = motion::parse_command(r, false, c);
    EXPECT_TRUE(e) << r;
    return e.value_or("");
}

motion::Bytes encode_ok(const Model& m, std::string_view r, std::vector<size_t>* ends = nullptr) {
    motion::Bytes out;
    Command c = parse_ok(r);
    auto e = motion::encode(m, c, out, ends);
    EXPECT_FALSE(e) << r << ": " << e.value_or("");
    return out;
}

const Model& ai() {
    static Model m = *builtin_model("ai-arm");
    return m;
}
const Model& dcr() {
    static Model m = *builtin_model("dc-arm");
    return m;
}
const Model& dcl() {
    static Model m = *builtin_model("dc-arm-left");
    return m;
}

}  // namespace

TEST(MotionParse, Forms) {
    auto c = parse_ok("30 20 10 -90 5");
    EXPECT_EQ(c.kind, Kind::move);
    EXPECT_DOUBLE_EQ(c.q[3], deg_to_rad(-90));
    EXPECT_EQ(parse_ok("move 1,2,3,4,5").q, parse_ok("1 2 3 4 5").q);
    c = parse_ok("joint 3 90 speed=20 t=1500");
    EXPECT_EQ(c.kind, Kind::joint);
    EXPECT_EQ(c.joint, 3);
    EXPECT_DOUBLE_EQ(*c.speed, deg_to_rad(20));
    EXPECT_DOUBLE_EQ(*c.t_ms, 1500);
    c = parse_ok("gripper close arm=left");
    EXPECT_EQ(c.gripper, motion::GripperTarget::close);
    EXPECT_EQ(c.arm, motion::Side::left);
    c = parse_ok("gripper 0.5", true);
    EXPECT_DOUBLE_EQ(c.angle, 0.5);
    c = parse_ok("read 1 present_position");
    EXPECT_EQ(c.kind, Kind::read);
    EXPECT_EQ(c.reg, "present_position");
    c = parse_ok("sync-write goal_position 1=512 2=0x200");
    ASSERT_EQ(c.sync.size(), 2u);
    EXPECT_EQ(c.sync[1], (std::pair<int, long>{2, 512}));
    c = parse_ok("torque all off");
    EXPECT_TRUE(c.all);
    EXPECT_FALSE(c.on);
    EXPECT_EQ(parse_ok("action").kind, Kind::action);
}

TEST(MotionParse, Errors) {
    EXPECT_NE(parse_err("1 2 3 4").find("expected 5 joint angles"), std::string::npos);
    EXPECT_NE(parse_err("joint 6 10").find("1..5"), std::string::npos);
    EXPECT_NE(parse_err("gripper wide").find("open, close"), std::string::npos);
    EXPECT_NE(parse_err("1 2 3 4 5 speed=-1").find("speed"), std::string::npos);
    EXPECT_NE(parse_err("1 2 3 4 5 arm=middle").find("arm=right"), std::string::npos);
    EXPECT_NE(parse_err("1 2 3 4 5 foo=1").find("unknown option"), std::string::npos);
    EXPECT_NE(parse_err("ping 254").find("0..253"), std::string::npos);
    EXPECT_NE(parse_err("ping 1 speed=3").find("motion records"), std::string::npos);
    EXPECT_NE(parse_err("fly 1").find("not a motion command"), std::string::npos);
    EXPECT_NE(parse_err("sync-write goal_position 1:5").find("ID=VALUE"), std::string::npos);
}

// Hand-worked: q2 = 30° on ai-arm. Servo 2: 512 + (1023/300)·30 = 614.3 -> 614 (0x266); servo 3
// mirrored: 512 - 102.3 = 409.7 -> 410 (0x19A); the others 512 (0x200). LEN = 6·3 + 4 = 0x16.
TEST(MotionEncode, AiArmSyncWriteByHand) {
    std::vector<size_t> ends;
    auto b = encode_ok(ai(), "0 30 0 0 0", &ends);
    const motion::Bytes expected = {0xFF, 0xFF, 0xFE, 0x16, 0x83, 0x1E, 0x02, 0x01, 0x00,
                                    0x02, 0x02, 0x66, 0x02, 0x03, 0x9A, 0x01, 0x04, 0x00,
                                    0x02, 0x05, 0x00, 0x02, 0x06, 0x00, 0x02, 0x28};
    EXPECT_EQ(b, expected);
    EXPECT_EQ(ends, std::vector<size_t>{expected.size()});
}

TEST(MotionEncode, AiArmJointGripperSpeed) {
    // joint 2 alone: the tandem pair only.
    auto b = encode_ok(ai(), "joint 2 30");
    auto r = dxl::parse_instruction(b);
    ASSERT_EQ(r.status, dxl::ParseStatus::ok);
    auto v = dxl::sync_write_view(r.packet);
    ASSERT_EQ(v.count, 2u);
    EXPECT_EQ(v.id(0), 2);
    EXPECT_EQ(v.id(1), 3);
    // speed=66.6 deg/s = 100 units of 0.666 deg/s: goal_position and moving_speed (4 bytes).
    b = encode_ok(ai(), "joint 1 0 speed=66.6");
    v = dxl::sync_write_view(dxl::parse_instruction(b).packet);
    EXPECT_EQ(v.data_length, 4);
    EXPECT_EQ(v.data(0)[2] | (v.data(0)[3] << 8), 100);
    // gripper close = 45° -> 512 + 153.45 = 665 as a WRITE to servo 7 at address 30.
    b = encode_ok(ai(), "gripper close");
    EXPECT_EQ(b, dxl::write(7, 30, dxl::le_bytes(665)));
}

// docs/dc-protocol.md's worked example from a record: joint 3 (full speed 6700/160·6 = 251.25 deg/s
// = SPEED 127) at 126.6142 deg/s -> SPEED 64, +90° -> 360 + 180 = 540.
TEST(MotionEncode, DcWorkedExample) {
    auto b = encode_ok(dcr(), "joint 3 90 speed=126.6142");
    EXPECT_EQ(b, (motion::Bytes{0xFF, 0xFF, 0x03, 0x06, 0x00, 0x01, 0x40, 0x1C, 0x02, 0x97}));
    // Without speed=: the documented default.
    b = encode_ok(dcr(), "joint 3 90");
    EXPECT_EQ(b[6], motion::kDcDefaultSpeed);
}

TEST(MotionEncode, DcArmPacketAndSides) {
    auto b = encode_ok(dcr(), "40 80 -110 -110 -30");
    auto d = dc::decode_arm_packet(b);
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.value.arm, 1);
    ASSERT_EQ(d.value.count, 5);
    EXPECT_EQ(d.value.joints[0].position, 360 + 80);
    EXPECT_EQ(d.value.joints[4].position, 360 - 60);
    // arm=left from a right-arm model: ARM 2, ids 7-11, mirrored directions (the left model's).
    b = encode_ok(dcr(), "40 80 -110 -110 -30 arm=left");
    d = dc::decode_arm_packet(b);
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.value.arm, 2);
    EXPECT_EQ(d.value.joints[0].id, 7);
    EXPECT_EQ(d.value.joints[0].position, 360 - 80);
    EXPECT_EQ(encode_ok(dcl(), "joint 1 10 arm=right"), encode_ok(dcr(), "joint 1 10"));
    EXPECT_EQ(encode_ok(dcl(), "gripper open"), encode_ok(dcr(), "gripper open arm=left"));
    // torque: hold (SPEED 0) at POS 360.
    EXPECT_EQ(encode_ok(dcr(), "torque 2 off"), dc::joint_write(2, 0, 0, 360));
    EXPECT_EQ(encode_ok(dcr(), "torque all on"), dc::joint_write(0xFE, 1, 0, 360));
    EXPECT_EQ(encode_ok(dcr(), "read 4"), dc::joint_read(4));
}

TEST(MotionEncode, BadRecordsEmitNothing) {
    auto bad = [](const Model& m, std::string_view r) {
        Command c = parse_ok(r);
        motion::Bytes out = {0xAA};
        std::vector<size_t> ends = {1};
        auto e = motion::encode(m, c, out, &ends);
        EXPECT_TRUE(e) << r;
        EXPECT_EQ(out, motion::Bytes{0xAA}) << r;
        EXPECT_EQ(ends, std::vector<size_t>{1}) << r;
        return e.value_or("");
    };
    EXPECT_NE(bad(ai(), "0 0 0 150 0").find("outside its limits"), std::string::npos);
    EXPECT_NE(bad(ai(), "write 1 goal_position 1024").find("outside 0..1023"), std::string::npos);
    EXPECT_NE(bad(ai(), "write 1 present_position 5").find("read-only"), std::string::npos);
    EXPECT_NE(bad(ai(), "write 1 bogus 5").find("not an RX-64 register"), std::string::npos);
    // 2048: one past the e-manual's 0 ~ 2,047 (wheel mode: bit 10 is the direction).
    EXPECT_NE(bad(ai(), "sync-write moving_speed 1=10 2=2048").find("id 2"), std::string::npos);
    EXPECT_NE(bad(ai(), "1 2 3 4 5 arm=right").find("one arm"), std::string::npos);
    EXPECT_NE(bad(ai(), "1 2 3 4 5 speed=0").find("speed=0"), std::string::npos);
    EXPECT_NE(bad(ai(), "1 2 3 4 5 speed=1000").find("above its limit"), std::string::npos);
    EXPECT_NE(bad(dcr(), "0 0 0 0 179").find("outside its limits"), std::string::npos);
    // DC SPEED 0 is hold (docs/dc-protocol.md): a move at speed 0 would never reach its goal.
    EXPECT_NE(bad(dcr(), "joint 2 30 speed=0").find("speed=0 cannot move a DC joint"), std::string::npos);
    EXPECT_NE(bad(dcr(), "10 10 10 10 10 speed=0").find("speed=0 cannot move a DC joint"), std::string::npos);
    EXPECT_NE(bad(dcr(), "gripper 10 speed=0").find("speed=0 cannot move a DC joint"), std::string::npos);
    EXPECT_NE(bad(dcr(), "action").find("not part of the DC protocol"), std::string::npos);
    EXPECT_NE(bad(dcr(), "write 3 goal_position 721").find("0..720"), std::string::npos);
    // Raw writes are checked for what they do to the joints: 1023 on servo 1 is +149.9 deg (the
    // limit is 149); a broadcast goal drives the mirrored tandem servos 2 and 3 apart.
    EXPECT_NE(bad(ai(), "write 1 goal_position 1023").find("outside its limits"), std::string::npos);
    EXPECT_NE(bad(ai(), "write 254 goal_position 600").find("tandem"), std::string::npos);
    EXPECT_NE(bad(ai(), "sync-write goal_position 2=600 3=600").find("tandem"), std::string::npos);
    EXPECT_NE(bad(dcr(), "write 1 goal_position 1").find("outside its limits"), std::string::npos);
    encode_ok(ai(), "write 1 goal_position 600");
    encode_ok(ai(), "sync-write goal_position 2=600 3=424");
}

TEST(MotionEncode, RawDynamixelOneToOne) {
    EXPECT_EQ(encode_ok(ai(), "ping 3"), dxl::ping(3));
    EXPECT_EQ(encode_ok(ai(), "read 1 present_position"), dxl::read(1, 36, 2));
    EXPECT_EQ(encode_ok(ai(), "read 1 36 8"), dxl::read(1, 36, 8));
    EXPECT_EQ(encode_ok(ai(), "write 1 0x1E 512"), dxl::write(1, 30, dxl::le_bytes(512)));
    const uint8_t one[] = {1};
    EXPECT_EQ(encode_ok(ai(), "reg-write 2 led 1"), dxl::reg_write(2, 25, one));
    EXPECT_EQ(encode_ok(ai(), "action"), dxl::action());
    EXPECT_EQ(encode_ok(ai(), "reset 4"), dxl::reset(4));
    EXPECT_EQ(encode_ok(ai(), "torque all on"), dxl::write(0xFE, 24, one));
    std::vector<dxl::SyncWriteEntry> e = {{1, {0x00, 0x02}}, {2, {0x10, 0x00}}};
    EXPECT_EQ(encode_ok(ai(), "sync-write goal_position 1=512 2=16"), dxl::sync_write(30, 2, e));
}

TEST(MotionTargets, TandemDisagreementIsAnError) {
    std::vector<dxl::SyncWriteEntry> e = {{2, {0x66, 0x02}}, {3, {0x66, 0x02}}};
    auto r = motion::targets_of_packet(ai(), dxl::sync_write(30, 2, e));
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error.find("tandem"), std::string::npos);
    auto ok = motion::targets_of_packet(ai(), encode_ok(ai(), "joint 2 30"));
    EXPECT_TRUE(ok.ok()) << ok.error;
    EXPECT_NEAR(rad_to_deg(*ok.targets.q[1]), 30, 0.15);
    EXPECT_FALSE(ok.targets.q[0]);
    auto unknown = motion::targets_of_packet(ai(), dxl::write(9, 30, dxl::le_bytes(1)));
    EXPECT_EQ(unknown.targets.unknown_ids, std::vector<int>{9});
    EXPECT_FALSE(motion::targets_of_packet(ai(), dxl::read(1, 36, 2)).targets.moves());
    EXPECT_FALSE(motion::targets_of_packet(ai(), motion::Bytes{0xFF, 0xFF}).ok());
}

// Property: parse(to_record(c)) == c for random commands of every kind.
TEST(MotionProperty, RecordRoundTrip) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> ang(-3, 3);
    std::uniform_int_distribution<int> id(0, 253), kind(0, int(Kind::backup)), val(0, 1023);
    for (int n = 0; n < 3000; ++n) {
        Command c;
        c.kind = static_cast<Kind>(kind(rng));
        switch (c.kind) {
            case Kind::move: for (auto& q : c.q) q = ang(rng); break;
            case Kind::joint: c.joint = 1 + id(rng) % 5; c.angle = ang(rng); break;
            case Kind::gripper:
                c.gripper = static_cast<motion::GripperTarget>(id(rng) % 3);
                if (c.gripper == motion::GripperTarget::angle) c.angle = ang(rng);
                break;
            case Kind::ping:
                c.all = n % 7 == 0;
                c.id = c.all ? 254 : id(rng);
                break;
            case Kind::reset: c.id = id(rng); break;
            case Kind::sync_read:
            case Kind::fast_sync_read:
                c.reg = n % 2 ? "present_position" : "132";
                for (int k = 0; k <= n % 4; ++k) c.ids.push_back(id(rng));
                break;
            case Kind::bulk_read:
            case Kind::fast_bulk_read:
            case Kind::bulk_write:
                for (int k = 0; k <= n % 3; ++k)
                    c.bulk.push_back({id(rng), k % 2 ? "goal_position" : "116",
                                      c.kind == Kind::bulk_write ? 0 : id(rng) % 3,
                                      c.kind == Kind::bulk_write ? val(rng) - 512 : 0});
                break;
            case Kind::reboot:
            case Kind::clear: c.id = n % 9 ? id(rng) : 254; break;
            case Kind::factory_reset:
                c.id = id(rng);
                c.scope = static_cast<motion::ResetScope>(n % 3);
                break;
            case Kind::backup:
                c.id = id(rng);
                c.backup = n % 2 ? motion::BackupOp::store : motion::BackupOp::restore;
                break;
            case Kind::action: c.id = 254; break;
            case Kind::read: c.id = id(rng); c.reg = "goal_position"; c.length = id(rng) % 3; break;
            case Kind::write:
            case Kind::reg_write: c.id = id(rng); c.reg = "moving_speed"; c.value = val(rng); break;
            case Kind::sync_write:
                c.reg = "30";
                for (int k = 0; k <= n % 4; ++k) c.sync.emplace_back(id(rng), val(rng));
                break;
            case Kind::torque:
                c.all = n % 2;
                c.id = c.all ? 254 : id(rng);
                c.on = n % 3;
                break;
        }
        const bool motion_kind = c.kind == Kind::move || c.kind == Kind::joint || c.kind == Kind::gripper;
        if (motion_kind && n % 2) c.speed = std::abs(ang(rng));
        if (motion_kind && n % 3 == 0) c.arm = n % 2 ? motion::Side::left : motion::Side::right;
        if (n % 5 == 0) c.t_ms = val(rng) * 1.5;
        const std::string rec = motion::to_record(c, true);
        Command back;
        auto e = motion::parse_command(rec, true, back);
        ASSERT_FALSE(e) << rec << ": " << *e;
        EXPECT_EQ(back, c) << rec;
    }
}

// Property: encode then decode is the identity, to within half a raw unit, for random valid
// motion commands on every built-in model; and raw commands come back field for field.
TEST(MotionProperty, EncodeDecodeIdentity) {
    std::mt19937 rng(777);
    for (const Model* m : {&ai(), &dcr(), &dcl()}) {
        std::uniform_real_distribution<double> u(0, 1);
        for (int n = 0; n < 2000; ++n) {
            Command c;
            c.kind = static_cast<Kind>(n % 3);
            auto pick = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
            if (c.kind == Kind::move)
                for (int i = 0; i < kThesisJointCount; ++i) c.q[i] = pick(m->joints[i].min, m->joints[i].max);
            else if (c.kind == Kind::joint) {
                c.joint = 1 + n % kThesisJointCount;
                c.angle = pick(m->joints[c.joint - 1].min, m->joints[c.joint - 1].max);
            } else {
                c.gripper = motion::GripperTarget::angle;
                c.angle = pick(m->gripper.min, m->gripper.max);
            }
            double vmax = m->gripper.max_speed;
            for (const auto& j : m->joints) vmax = std::min(vmax, j.max_speed);
            if (n % 2) c.speed = pick(0.05, 1.0) * vmax;
            motion::Bytes b;
            std::vector<size_t> ends;
            auto e = motion::encode(*m, c, b, &ends);
            ASSERT_FALSE(e) << motion::to_record(c, false) << ": " << *e;
            ASSERT_EQ(ends.size(), 1u);
            auto t = motion::targets_of_packet(*m, b);
            ASSERT_TRUE(t.ok()) << t.error;
            auto check = [&](const Actuator& act, std::optional<double> got, double want,
                             std::optional<double> got_speed, double max_speed) {
                ASSERT_TRUE(got);
                const double half_unit = deg_to_rad(0.5 / act.units_per_degree) * 1.000001;
                EXPECT_NEAR(*got, want, half_unit);
                if (c.speed) {
                    ASSERT_TRUE(got_speed);
                    const double half = deg_to_rad(0.5 / act.speed_units_per_deg_s) * 1.000001;
                    // Tiny speeds round up to one unit (never to 0 = hold / full speed).
                    if (rad_to_deg(*c.speed) * act.speed_units_per_deg_s >= 0.5) {
                        EXPECT_NEAR(*got_speed, *c.speed, half);
                    }
                    EXPECT_LE(*got_speed, max_speed * 1.01);
                }
            };
            if (c.kind == Kind::move) {
                for (int i = 0; i < kThesisJointCount; ++i)
                    check(m->joints[i].actuator, t.targets.q[i], c.q[i], t.targets.speed[i],
                          m->joints[i].max_speed);
            } else if (c.kind == Kind::joint) {
                const int i = c.joint - 1;
                check(m->joints[i].actuator, t.targets.q[i], c.angle, t.targets.speed[i],
                      m->joints[i].max_speed);
                for (int k = 0; k < kThesisJointCount; ++k)
                    if (k != i) {
                        EXPECT_FALSE(t.targets.q[k]);
                    }
            } else {
                check(m->gripper.actuator, t.targets.gripper, c.angle, t.targets.gripper_speed,
                      m->gripper.max_speed);
            }
        }
    }
    // Raw Dynamixel commands: the packet carries exactly the record's fields.
    std::uniform_int_distribution<int> id(0, 253);
    for (int n = 0; n < 500; ++n) {
        const auto& table = dxl::rx64_control_table();
        const auto& reg = table[size_t(n) % table.size()];
        if (reg.access == dxl::Access::read_only) continue;
        std::uniform_int_distribution<long> v(reg.min, reg.max);
        Command c;
        c.kind = n % 2 ? Kind::write : Kind::reg_write;
        c.id = id(rng);
        c.reg = std::string(reg.name);
        c.value = v(rng);
        motion::Bytes b;
        ASSERT_FALSE(motion::encode(ai(), c, b));
        auto r = dxl::parse_instruction(b);
        ASSERT_EQ(r.status, dxl::ParseStatus::ok);
        EXPECT_EQ(r.packet.id, c.id);
        EXPECT_EQ(r.packet.code, n % 2 ? 0x03 : 0x04);
        EXPECT_EQ(r.packet.params[0], reg.address);
        long got = r.packet.params[1];
        if (reg.size == 2) got |= long(r.packet.params[2]) << 8;
        EXPECT_EQ(got, c.value);
        EXPECT_FALSE(dxl::check_write(reg.address, r.packet.params.subspan(1), dxl::known_image(dxl::rx64_default_memory())));
    }
}
