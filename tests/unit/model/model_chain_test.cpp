// Model files of any serial chain (issue 15): a kinematics-only model of two joints, one
// revolute and one prismatic, in modified DH with a tool offset, read, written back and read
// again, its forward kinematics against a pose worked by hand; the joint count's bounds; a
// joint's servo model checked against the registry and the model's protocol.
#include <gtest/gtest.h>

#include "arm/kinematics/chain.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/model/model.hpp"

namespace arm {
namespace {

const char* kTwoJoints = R"(name = "turn-and-slide"
protocol = "none"
dh_convention = "modified"
[tool]
xyz_mm = [0, 0, 10]
rpy_deg = [0, 0, 0]
[[joint]]
name = "turn"
dh = { alpha_deg = 0, a_mm = 0, d_mm = 100, theta_offset_deg = 0 }
limits_deg = [-180, 180]
max_speed_deg_s = 90
max_accel_deg_s2 = 180
[[joint]]
name = "slide"
type = "prismatic"
dh = { alpha_deg = 90, a_mm = 50, d_mm = 0, theta_offset_deg = 0 }
limits_mm = [0, 200]
max_speed_mm_s = 100
max_accel_mm_s2 = 200
)";

// Modified DH, T_i = Rot(x, α_{i-1}) Trans(x, a_{i-1}) Rot(z, θ_i) Trans(z, d_i).
// q1 = 90 deg: frame 1 at (0, 0, 100), x1 = (0, 1, 0), y1 = (-1, 0, 0), z1 = (0, 0, 1).
// q2 = 30 mm: frame 2 = Rot(x1, 90 deg) Trans(x, 50) Trans(z, 30); its z axis is Rot(x, 90)
// z = -y1 = (1, 0, 0); its origin (0, 0, 100) + 50 x1 + 30 z2 = (30, 50, 100).
// The tool, 10 mm along z2: (40, 50, 100).
TEST(ModelChain, RevoluteAndPrismaticInModifiedDhWithATool) {
    const Model m = parse_model_toml(kTwoJoints, "two.toml");
    ASSERT_EQ(m.joints.size(), 2u);
    EXPECT_EQ(m.protocol, Protocol::none);
    EXPECT_EQ(m.convention, DhConvention::modified);
    EXPECT_EQ(m.joints[1].type, JointType::prismatic);
    EXPECT_DOUBLE_EQ(m.joints[1].max, 200.0) << "a prismatic joint's limits stay in mm";
    JointVector q(2);
    q << deg_to_rad(90.0), 30.0;
    const Eigen::Vector3d p = fk_position(m, q);
    EXPECT_NEAR(p.x(), 40.0, 1e-9);
    EXPECT_NEAR(p.y(), 50.0, 1e-9);
    EXPECT_NEAR(p.z(), 100.0, 1e-9);
    EXPECT_FALSE(has_thesis_structure(m));
    // The general chain (numeric IK's, the Jacobian's) says the same.
    EXPECT_TRUE(chain_fk(chain_of_model(m), q).translation().isApprox(p, 1e-12));

    // Written and read back: the same model, field by field, and the same pose.
    const Model back = parse_model_toml(model_to_toml(m), "back.toml");
    ASSERT_EQ(back.joints.size(), 2u);
    EXPECT_EQ(back.convention, m.convention);
    EXPECT_EQ(back.joints[1].type, JointType::prismatic);
    EXPECT_DOUBLE_EQ(back.joints[1].dh.alpha, m.joints[1].dh.alpha);
    EXPECT_DOUBLE_EQ(back.joints[1].dh.a, 50.0);
    EXPECT_EQ(back.tool.xyz, m.tool.xyz);
    EXPECT_TRUE(fk_position(back, q).isApprox(p, 1e-12));
}

std::string with_joints(int n) {
    std::string text = R"(name = "n"
protocol = "none"
)";
    for (int i = 0; i < n; ++i)
        text += R"([[joint]]
name = "j"
dh = { alpha_deg = 0, a_mm = 10, d_mm = 0, theta_offset_deg = 0 }
limits_deg = [-90, 90]
max_speed_deg_s = 90
max_accel_deg_s2 = 180
)";
    return text;
}

TEST(ModelChain, OneToEightJoints) {
    for (int n : {1, 8}) EXPECT_EQ(parse_model_toml(with_joints(n), "n.toml").joints.size(), static_cast<size_t>(n));
    try {
        parse_model_toml(with_joints(9), "nine.toml");
        ADD_FAILURE() << "nine joints accepted";
    } catch (const ModelError& e) {
        EXPECT_EQ(e.field(), "joint") << e.what();
        EXPECT_NE(std::string(e.what()).find("1 to 8"), std::string::npos) << e.what();
    }
    // A model made in code is held to the same bound.
    Model nine = parse_model_toml(with_joints(8), "eight.toml");
    nine.joints.push_back(nine.joints.back());
    EXPECT_THROW(validate_model(nine, "nine"), ModelError);
    try {
        parse_model_toml(with_joints(0), "none.toml");
        ADD_FAILURE() << "no joints accepted";
    } catch (const ModelError& e) {
        EXPECT_EQ(e.field(), "joint") << e.what();
    }
}

// A joint's servo must be a registry model of the model's protocol: the ai-arm (Protocol 1.0)
// takes RX-64 servos, not an XM430-W350 (2.0) or a name the registry does not have.
TEST(ModelChain, AJointsServoIsARegistryModelOfTheProtocol) {
    Model m = *builtin_model("ai-arm");
    m.joints[0].actuator.servo = "RX-64";
    EXPECT_NO_THROW(validate_model(m, "ai-arm"));
    for (const char* bad : {"XM430-W350", "RX-65"}) {
        m.joints[0].actuator.servo = bad;
        EXPECT_THROW(validate_model(m, "ai-arm"), ModelError) << bad;
    }
}

}  // namespace
}  // namespace arm
