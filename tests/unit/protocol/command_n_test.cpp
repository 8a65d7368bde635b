// Motion records of n joints (issues 14, 15): records parsed for a model's shape (RecordShape),
// encoded for models of 4 and 6 joints (tests/data), and read back by targets_of_packet.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "arm/base/units.hpp"
#include "arm/protocol/command.hpp"

using namespace arm;
using motion::Command;
using motion::Kind;

namespace {

const Model& model_file(const char* name) {
    static std::map<std::string, Model> models;
    auto it = models.find(name);
    if (it == models.end())
        it = models.emplace(name, load_model_file(std::string(ARM_SOURCE_DIR) + "/tests/data/" + name)).first;
    return it->second;
}

std::string parse_err(std::string_view r, motion::RecordShape shape) {
    Command c;
    auto e = motion::parse_command(r, false, c, shape);
    EXPECT_TRUE(e) << r;
    return e.value_or("");
}

}  // namespace

TEST(MotionShape, ParsesTheModelsJoints) {
    Command c;
    ASSERT_FALSE(motion::parse_command("move 1 2 3 4", false, c, {4, true}));
    EXPECT_EQ(c.q.size(), 4);
    EXPECT_DOUBLE_EQ(c.q[3], deg_to_rad(4));
    ASSERT_FALSE(motion::parse_command("1 2 3 4 5 6 7 8", false, c, {8, true}));
    EXPECT_EQ(c.q.size(), 8);
    EXPECT_DOUBLE_EQ(c.q[7], deg_to_rad(8));
    ASSERT_FALSE(motion::parse_command("joint 6 -5", false, c, {6, true}));
    EXPECT_EQ(c.joint, 6);
    EXPECT_EQ(parse_err("move 1 2 3 4 5", {4, true}), "expected 4 joint angles q1 q2 q3 q4, got 5");
    EXPECT_EQ(parse_err("move 1 2", {1, true}), "expected 1 joint angle q1, got 2");
    EXPECT_EQ(parse_err("joint 5 1", {4, true}), "'5' is not a joint (expected 1..4)");
    EXPECT_EQ(parse_err("gripper open", {2, false}), "the model has no gripper (its file has no [gripper])");
    // The default shape is the thesis arms' (five joints and a gripper), as before.
    EXPECT_EQ(parse_err("move 1 2 3 4", {}), "expected 5 joint angles q1 q2 q3 q4 q5, got 4");
    // The record text of an n-joint move reads back to the same command (in radians: degrees
    // printed and read back may differ in the last bit).
    ASSERT_FALSE(motion::parse_command("move 1 2 3 4 5 6 speed=3", false, c, {6, true}));
    Command back;
    ASSERT_FALSE(motion::parse_command(motion::to_record(c, true), true, back, {6, true}));
    EXPECT_EQ(back, c);
}

TEST(MotionShape, EncoderRefusesAnotherShape) {
    const Model& m4 = model_file("arm4-dxl1.toml");
    Command c;
    ASSERT_FALSE(motion::parse_command("move 1 2 3 4 5", false, c));  // a five-joint record
    motion::Bytes out;
    EXPECT_EQ(motion::encode(m4, c, out).value_or(""), "expected 4 joint angles q1 q2 q3 q4, got 5");
    ASSERT_FALSE(motion::parse_command("joint 5 1", false, c));
    EXPECT_EQ(motion::encode(m4, c, out).value_or(""), "'5' is not a joint (expected 1..4)");
    EXPECT_TRUE(out.empty());
}

// Property: on the 4- and 6-joint models, encode then targets_of_packet gives every joint's
// angle back to within half a raw unit (RX-64: 0.5 / 3.41 deg), and the joints a record does not
// name are untouched.
TEST(MotionShape, EncodeDecodeIdentityOnNJoints) {
    std::mt19937 rng(4242);
    std::uniform_real_distribution<double> u(0, 1);
    for (const char* file : {"arm4-dxl1.toml", "arm6-dxl1.toml"}) {
        const Model& m = model_file(file);
        const int n = joint_count(m);
        for (int k = 0; k < 500; ++k) {
            Command c;
            c.kind = k % 2 ? Kind::move : Kind::joint;
            c.q.n = n;
            for (int i = 0; i < n; ++i)
                c.q[size_t(i)] = m.joints[size_t(i)].min + (m.joints[size_t(i)].max - m.joints[size_t(i)].min) * u(rng);
            c.joint = 1 + k % n;
            c.angle = c.q[size_t(c.joint - 1)];
            motion::Bytes b;
            ASSERT_FALSE(motion::encode(m, c, b)) << file << " " << motion::to_record(c, false);
            const auto t = motion::targets_of_packet(m, b);
            ASSERT_TRUE(t.ok()) << t.error;
            for (int i = 0; i < n; ++i) {
                const double half = deg_to_rad(0.5 / m.joints[size_t(i)].actuator.units_per_degree) * 1.000001;
                if (c.kind == Kind::move || i == c.joint - 1) {
                    ASSERT_TRUE(t.targets.q[size_t(i)]) << file << " joint " << i + 1;
                    EXPECT_NEAR(*t.targets.q[size_t(i)], c.q[size_t(i)], half);
                } else {
                    EXPECT_FALSE(t.targets.q[size_t(i)]) << file << " joint " << i + 1;
                }
            }
            EXPECT_FALSE(t.targets.gripper);
        }
    }
}
