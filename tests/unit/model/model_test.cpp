#include "arm/model/model.hpp"

#include <gtest/gtest.h>

#include <random>

#include "arm/kinematics/chain.hpp"
#include "arm/kinematics/fk.hpp"

namespace arm {
namespace {

TEST(Model, BuiltinsValidate) {
    ASSERT_EQ(builtin_model_names().size(), 5u);  // a loop over none would check nothing
    for (auto& name : builtin_model_names()) {
        auto m = builtin_model(name);
        ASSERT_TRUE(m) << name;
        EXPECT_NO_THROW(validate_model(*m, name));
    }
    EXPECT_FALSE(builtin_model("no-such-arm"));
}

TEST(Model, AiArmHasOneTandemJointAndSevenServos) {
    Model m = *builtin_model("ai-arm");
    int servos = 0, tandem = 0;
    for (auto& j : m.joints) {
        servos += static_cast<int>(j.actuator.devices.size());
        if (j.actuator.devices.size() == 2) {
            ++tandem;
            EXPECT_EQ(j.actuator.devices[0].direction, -j.actuator.devices[1].direction);
        }
    }
    servos += static_cast<int>(m.gripper.actuator.devices.size());
    EXPECT_EQ(servos, 7);
    EXPECT_EQ(tandem, 1);
    EXPECT_EQ(m.joints[1].actuator.devices.size(), 2u);  // the shoulder
}

TEST(Model, DcArmsUseControllerIds) {
    Model r = *builtin_model("dc-arm"), l = *builtin_model("dc-arm-left");
    for (int i = 0; i < kThesisJointCount; ++i) {
        EXPECT_EQ(r.joints[i].actuator.devices[0].id, i + 1);
        EXPECT_EQ(l.joints[i].actuator.devices[0].id, i + 7);
        // Mirror-built: the same raw command moves the left arm to the mirror image.
        EXPECT_EQ(r.joints[i].actuator.devices[0].direction, -l.joints[i].actuator.devices[0].direction);
    }
    EXPECT_EQ(r.gripper.actuator.devices[0].id, 6);
    EXPECT_EQ(l.gripper.actuator.devices[0].id, 12);
    EXPECT_EQ(r.arm_id, 1);
    EXPECT_EQ(l.arm_id, 2);
    // Table 2.3: shoulder pitch 415:1 with a 500-line encoder.
    EXPECT_EQ(r.joints[0].drive.gear_ratio, 415);
    EXPECT_EQ(r.joints[0].drive.encoder_cpr, 500);
}

TEST(Model, DefaultLimitsAdmitTheExperimentPoses) {
    // Tables 5.1-5.3 and the four exact solutions of the Table 5.2 pose (docs/thesis-errata.md).
    struct Case { const char* model; double q[5]; };
    const Case cases[] = {
        {"ai-arm", {30, 55, -120, -90, 10}},     {"dc-arm", {40, 80, -110, -110, -30}},
        {"dc-arm", {40, 110, -110, -110, -60}},  {"dc-arm", {40, 80, 70, 110, 150}},
        {"dc-arm", {-140, -80, -110, 110, 150}}, {"dc-arm", {-140, -80, 70, -110, -30}},
        {"dc-arm-left", {40, 80, -110, -110, -30}},
    };
    for (auto& c : cases) {
        Model m = *builtin_model(c.model);
        JointVector q(kThesisJointCount);
        for (int i = 0; i < kThesisJointCount; ++i) q[i] = deg_to_rad(c.q[i]);
        EXPECT_FALSE(first_joint_outside_limits(m, q)) << c.model;
    }
}

// Every built-in printed as a model file reads back to an equal model (every field the file
// carries) with the same FK; the joint count is each model's own (4, 5 or 6).
void expect_same_actuator(const Actuator& a, const Actuator& b, const std::string& where) {
    EXPECT_EQ(a.servo, b.servo) << where;
    ASSERT_EQ(a.devices.size(), b.devices.size()) << where;
    for (size_t k = 0; k < a.devices.size(); ++k) {
        EXPECT_EQ(a.devices[k].id, b.devices[k].id) << where;
        EXPECT_EQ(a.devices[k].direction, b.devices[k].direction) << where;
    }
    EXPECT_EQ(a.units_per_degree, b.units_per_degree) << where;
    EXPECT_EQ(a.zero_units, b.zero_units) << where;
    EXPECT_EQ(a.raw_min, b.raw_min) << where;
    EXPECT_EQ(a.raw_max, b.raw_max) << where;
    EXPECT_EQ(a.speed_units_per_deg_s, b.speed_units_per_deg_s) << where;
    EXPECT_EQ(a.speed_raw_max, b.speed_raw_max) << where;
}

void expect_same_joint(const Joint& a, const Joint& b, const std::string& where) {
    EXPECT_EQ(a.name, b.name) << where;
    EXPECT_EQ(a.type, b.type) << where;
    EXPECT_NEAR(a.dh.alpha, b.dh.alpha, 1e-15) << where;
    EXPECT_EQ(a.dh.a, b.dh.a) << where;
    EXPECT_EQ(a.dh.d, b.dh.d) << where;
    EXPECT_NEAR(a.dh.theta_offset, b.dh.theta_offset, 1e-15) << where;
    EXPECT_NEAR(a.min, b.min, 1e-15) << where;
    EXPECT_NEAR(a.max, b.max, 1e-15) << where;
    EXPECT_NEAR(a.max_speed, b.max_speed, 1e-15) << where;
    EXPECT_NEAR(a.max_accel, b.max_accel, 1e-15) << where;
    expect_same_actuator(a.actuator, b.actuator, where);
    EXPECT_EQ(a.drive.gear_ratio, b.drive.gear_ratio) << where;
}

TEST(Model, TomlRoundTrip) {
    std::mt19937_64 rng(71);
    for (auto& name : builtin_model_names()) {
        Model a = *builtin_model(name);
        Model b = parse_model_toml(model_to_toml(a), name + ".toml");
        EXPECT_EQ(a.name, b.name);
        EXPECT_EQ(a.description, b.description);
        EXPECT_EQ(a.protocol, b.protocol);
        EXPECT_EQ(a.arm_id, b.arm_id);
        EXPECT_EQ(a.convention, b.convention);
        EXPECT_EQ(a.serial.baud, b.serial.baud);
        EXPECT_EQ(a.serial.return_delay_us, b.serial.return_delay_us);
        EXPECT_LT((a.tool.xyz - b.tool.xyz).norm(), 1e-12) << name;
        EXPECT_LT((a.tool.rpy - b.tool.rpy).norm(), 1e-15) << name;
        ASSERT_EQ(joint_count(a), joint_count(b)) << name;
        for (int i = 0; i < joint_count(a); ++i)
            expect_same_joint(a.joints[i], b.joints[i], name + " joint " + std::to_string(i + 1));
        ASSERT_EQ(a.has_gripper, b.has_gripper) << name;
        if (a.has_gripper) {
            EXPECT_NEAR(a.gripper.open, b.gripper.open, 1e-15) << name;
            EXPECT_NEAR(a.gripper.close, b.gripper.close, 1e-15) << name;
            EXPECT_NEAR(a.gripper.min, b.gripper.min, 1e-15) << name;
            EXPECT_NEAR(a.gripper.max, b.gripper.max, 1e-15) << name;
            expect_same_actuator(a.gripper.actuator, b.gripper.actuator, name + " gripper");
        }
        const SerialChain ca = chain_of_model(a), cb = chain_of_model(b);
        for (int k = 0; k < 100; ++k) {
            JointVector q(joint_count(a));
            for (int i = 0; i < joint_count(a); ++i)
                q[i] = std::uniform_real_distribution<double>(a.joints[i].min, a.joints[i].max)(rng);
            const Eigen::Isometry3d ta = chain_fk(ca, q), tb = chain_fk(cb, q);
            ASSERT_LT((ta.translation() - tb.translation()).norm(), 1e-9) << name;
            ASSERT_LT((ta.linear() - tb.linear()).cwiseAbs().maxCoeff(), 1e-12) << name;
        }
    }
}

std::string with_replaced(std::string text, const std::string& from, const std::string& to) {
    auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

int line_of(const std::string& text, const std::string& needle) {
    auto at = text.find(needle);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

TEST(Model, BadFilesNameLineAndField) {
    const std::string good = model_to_toml(*builtin_model("dc-arm"));
    struct Case { std::string text; std::string field; int line; };
    std::string bad_alpha = with_replaced(good, "alpha_deg = 90.0", "alpha_deg = 45.0");
    std::string bad_type = with_replaced(good, "baud = 115200", "baud = \"fast\"");
    std::string typo = with_replaced(good, "max_accel_deg_s2", "max_acel_deg_s2");
    std::string bad_dir = with_replaced(good, "direction = 1", "direction = 2");
    std::string syntax = with_replaced(good, "name = \"elbow\"", "name = elbow\"");
    const Case cases[] = {
        {bad_alpha, "joint[2].dh.alpha_deg", line_of(bad_alpha, "alpha_deg = 45.0")},
        {bad_type, "serial.baud", line_of(bad_type, "baud = \"fast\"")},
        {typo, "joint[1].max_acel_deg_s2", line_of(typo, "max_acel_deg_s2")},
        {bad_dir, "joint[1].actuator.devices[0].direction", line_of(bad_dir, "direction = 2")},
        {syntax, "", line_of(syntax, "name = elbow\"")},
    };
    for (auto& c : cases) {
        try {
            parse_model_toml(c.text, "my.toml");
            ADD_FAILURE() << "accepted a bad model: " << c.field;
        } catch (const ModelError& e) {
            EXPECT_EQ(e.field(), c.field) << e.what();
            EXPECT_EQ(e.file(), "my.toml");
            if (c.line) {
                EXPECT_EQ(e.line(), c.line) << e.what();
            }
            EXPECT_NE(std::string(e.what()).find("my.toml"), std::string::npos);
        }
    }
}

TEST(Model, RawMapping) {
    Model m = *builtin_model("ai-arm");
    const Actuator& sh = m.joints[1].actuator;
    // Tandem pair: +30° is 512 + 30·1023/300 on one servo and 512 - that on the other.
    EXPECT_NEAR(angle_to_raw(sh, sh.devices[0], deg_to_rad(30)), 512 + 102.3, 1e-9);
    EXPECT_NEAR(angle_to_raw(sh, sh.devices[1], deg_to_rad(30)), 512 - 102.3, 1e-9);
    EXPECT_NEAR(raw_to_angle(sh, sh.devices[1], 512 - 102.3), deg_to_rad(30), 1e-12);
    Model dc = *builtin_model("dc-arm");
    const Actuator& j3 = dc.joints[2].actuator;
    EXPECT_NEAR(angle_to_raw(j3, j3.devices[0], deg_to_rad(90)), 540, 1e-9);  // docs/dc-protocol.md
    EXPECT_EQ(joint_of_device(m, 3), 1);
    EXPECT_EQ(joint_of_device(m, 7), -1);
    EXPECT_FALSE(joint_of_device(m, 8));
}

}  // namespace
}  // namespace arm
