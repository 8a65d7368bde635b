// The built-in models beside the thesis arms (issue 15): the OpenManipulator-X and the UR5, each
// against poses worked by hand from its published dimensions, and the OpenManipulator-X against
// the state its controller prints on the e-manual page the model is read from.
#include <gtest/gtest.h>

#include "arm/kinematics/chain.hpp"
#include "arm/model/model.hpp"
#include "arm/registry/registry.hpp"

namespace arm {
namespace {

Eigen::Isometry3d fk(const Model& m, std::initializer_list<double> q_deg) {
    JointVector q(static_cast<Eigen::Index>(q_deg.size()));
    Eigen::Index i = 0;
    for (double v : q_deg) q[i++] = deg_to_rad(v);
    return chain_fk(chain_of_model(m), q);
}

void expect_near(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol) {
    EXPECT_NEAR(got.x(), want.x(), tol);
    EXPECT_NEAR(got.y(), want.y(), tol);
    EXPECT_NEAR(got.z(), want.z(), tol);
}

// e-manual, docs/en/platform/openmanipulator_x/ros_controller_package.md: joint 2 is 58 mm above
// joint 1's frame; joint 3 is 24 mm forward and 128 mm up of joint 2; joint 4 124 mm forward of
// joint 3; the gripper's tool point 130 mm forward of joint 4 (all at q = 0).
TEST(BuiltinModels, OpenManipulatorXAtZeroByHand) {
    const Eigen::Isometry3d t = fk(*builtin_model("openmanipulator-x"), {0, 0, 0, 0});
    // x = 24 + 124 + 130 = 278, z = 58 + 128 = 186; the gripper points forward (+x).
    expect_near(t.translation(), {278, 0, 186}, 1e-9);
    expect_near(t.linear().col(2), {1, 0, 0}, 1e-12);
}

TEST(BuiltinModels, OpenManipulatorXRaisedForearmByHand) {
    // q = (90, 0, -90, 90) deg. Joint 3 at -90 deg about +y turns link 3 straight up, joint 4 at
    // +90 deg turns the gripper level again: in the arm's plane, forward = 24 + 130 = 154 and up
    // = 58 + 128 + 124 = 310. Joint 1 at 90 deg turns that plane from +x onto +y: (0, 154, 310),
    // the gripper pointing along +y.
    const Eigen::Isometry3d t = fk(*builtin_model("openmanipulator-x"), {90, 0, -90, 90});
    expect_near(t.translation(), {0, 154, 310}, 1e-9);
    expect_near(t.linear().col(2), {0, 1, 0}, 1e-12);
}

// The same page prints the controller's state at q = (-0.043, -0.052, 0.546, 1.083) rad: joint 3
// at (0.029, -0.001, 0.204) m and joint 4 at (0.138, -0.005, 0.145) m in its world frame, whose
// joint1 frame (the model's frame 0) is at (0.012, 0, 0.017) m; the gripper's x axis (the
// controller's approach) (-0.006, 0.000, -1.000). Printed to 1 mm and 3 digits of a radian, so
// within 1.5 mm.
TEST(BuiltinModels, OpenManipulatorXMatchesTheControllersPrintout) {
    const Model m = *builtin_model("openmanipulator-x");
    JointVector q(4);
    q << -0.043, -0.052, 0.546, 1.083;
    std::vector<Eigen::Isometry3d> frames;
    chain_frames(chain_of_model(m), q, frames);
    const Eigen::Vector3d world(12, 0, 17);  // [mm]
    expect_near(frames[1].translation() + world, {29, -1, 204}, 1.5);   // frame 2: joint 3's axis
    expect_near(frames[2].translation() + world, {138, -5, 145}, 1.5);  // frame 3: joint 4's axis
    expect_near(frames[4].linear().col(2), {-0.006, 0, -1}, 2e-3);
}

TEST(BuiltinModels, OpenManipulatorXBusAndLimits) {
    const Model m = *builtin_model("openmanipulator-x");
    EXPECT_EQ(m.protocol, Protocol::dynamixel2);
    EXPECT_EQ(m.serial.baud, 1000000);
    ASSERT_EQ(joint_count(m), 4);
    ASSERT_TRUE(m.has_gripper);
    for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(m.joints[i].actuator.devices.size(), 1u);
        EXPECT_EQ(m.joints[i].actuator.devices[0].id, 11 + i);
        EXPECT_EQ(m.joints[i].actuator.servo, "XM430-W350");
        // 46 rpm x 6 deg/s per rpm = 276 deg/s (specification.md).
        EXPECT_NEAR(m.joints[i].max_speed, deg_to_rad(276), 1e-12);
    }
    EXPECT_EQ(m.gripper.actuator.devices[0].id, 15);
    // XM430-W350 (e-manual docs/en/dxl/x/xm430-w350.md): 4,096 ticks per turn, 2,048 at the
    // middle: +90 deg is raw 2048 + 1024 = 3072, -45 deg raw 2048 - 512 = 1536.
    const Actuator& a = m.joints[1].actuator;
    EXPECT_NEAR(angle_to_raw(a, a.devices[0], deg_to_rad(90)), 3072, 1e-9);
    EXPECT_NEAR(angle_to_raw(a, a.devices[0], deg_to_rad(-45)), 1536, 1e-9);
    // Speed unit 0.229 rpm = 1.374 deg/s: 276 deg/s is 200.87 units.
    EXPECT_NEAR(rad_to_deg(m.joints[0].max_speed) * a.speed_units_per_deg_s, 276 / 1.374, 1e-9);
    // The page's limits [rad]; joint 1's ±3.142 held to the servo's turn: raw 0 is -180 deg and
    // raw 4,095 is (4095 - 2048) / (4096 / 360) = 179.912 deg.
    EXPECT_NEAR(rad_to_deg(m.joints[0].min), -180, 1e-9);
    EXPECT_NEAR(rad_to_deg(m.joints[0].max), 2047 * 360.0 / 4096, 1e-9);
    EXPECT_EQ(m.joints[1].min, -2.050);
    EXPECT_EQ(m.joints[1].max, 1.571);
    EXPECT_EQ(m.joints[2].min, -1.571);
    EXPECT_EQ(m.joints[2].max, 1.530);
    EXPECT_EQ(m.joints[3].min, -1.800);
    EXPECT_EQ(m.joints[3].max, 2.000);
    // Gripper: ±0.010 m of finger travel at 0.015 m per servo rad = ±0.6667 rad.
    EXPECT_NEAR(m.gripper.max, 0.010 / 0.015, 1e-12);
    EXPECT_NEAR(m.gripper.min, -0.010 / 0.015, 1e-12);
    EXPECT_FALSE(has_thesis_structure(m));
}

TEST(BuiltinModels, Ur5IsKinematicsOnly) {
    const Model m = *builtin_model("ur5");
    EXPECT_EQ(m.protocol, Protocol::none);
    EXPECT_FALSE(m.has_gripper);
    ASSERT_EQ(joint_count(m), 6);
    for (const Joint& j : m.joints) {
        EXPECT_TRUE(j.actuator.devices.empty());
        EXPECT_NEAR(rad_to_deg(j.min), -360, 1e-12);
        EXPECT_NEAR(rad_to_deg(j.max), 360, 1e-12);
        EXPECT_NEAR(rad_to_deg(j.max_speed), 180, 1e-12);  // UR5 technical specifications
    }
    EXPECT_FALSE(bus_motion_problem(m).empty());
}

TEST(BuiltinModels, Ur5ShoulderUpByHand) {
    // q2 = -90 deg turns the upper arm and forearm (a2 + a3 = -817.25) from -x onto the base's
    // axis: -817.25 along x rotated -90 deg about y1 (the world's -y, since alpha1 = 90) points
    // up, so z = d1 + 817.25 = 906.409; d4 = 109.15 and d6 = 82.3 still along -y, and d5 = 94.65
    // now along -x (the wrist turned with the arm).
    const Eigen::Vector3d p = fk(*builtin_model("ur5"), {0, -90, 0, 0, 0, 0}).translation();
    expect_near(p, {-94.65, -(109.15 + 82.3), 89.159 + 425 + 392.25}, 1e-9);
}

}  // namespace
}  // namespace arm
