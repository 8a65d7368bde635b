// arm-traj's joint limits (trajectory_limits.hpp): the model's, lowered by --max-speed and
// --max-accel; a URDF's joints, which have no acceleration (and a velocity of 0 has no speed),
// take the option's value, and without it the joint and the option are named.
#include <gtest/gtest.h>

#include "arm/base/units.hpp"
#include "arm/kinematics/chain.hpp"
#include "trajectory_limits.hpp"

namespace armcli {
namespace {

// A two-joint chain as a URDF gives it: velocities 2 and 0 rad/s, no accelerations.
arm::Model urdf_like() {
    arm::SerialChain c;
    c.joints.resize(2);
    c.joints[0].name = "yaw";
    c.joints[0].max_velocity = 2;
    c.joints[1].name = "pitch";
    return arm::model_of_chain(c, "two", "a URDF's chain");
}

TEST(TrajectoryLimits, AModelsLimitsAreLoweredByTheOptionsNeverRaised) {
    const arm::Model ur5 = *arm::builtin_model("ur5");  // 180 deg/s, 360 deg/s² every joint
    std::string error;
    auto l = trajectory_limits(ur5, std::nullopt, std::nullopt, error);
    ASSERT_TRUE(l);
    EXPECT_DOUBLE_EQ(l->max_speed[0], ur5.joints[0].max_speed);
    EXPECT_DOUBLE_EQ(l->max_accel[5], ur5.joints[5].max_accel);
    l = trajectory_limits(ur5, 60.0, 1000.0, error);
    ASSERT_TRUE(l);
    EXPECT_DOUBLE_EQ(l->max_speed[2], arm::deg_to_rad(60));  // lowered
    EXPECT_DOUBLE_EQ(l->max_accel[2], ur5.joints[2].max_accel);  // 1000 > 360: the model's kept
}

TEST(TrajectoryLimits, AUrdfsMissingLimitsComeFromTheOptionsOrAreNamed) {
    std::string error;
    EXPECT_FALSE(trajectory_limits(urdf_like(), 50.0, std::nullopt, error));
    EXPECT_EQ(error, "model two gives joint 1 (yaw) no acceleration limit (a URDF has none): give --max-accel DEG_PER_S2");
    EXPECT_FALSE(trajectory_limits(urdf_like(), std::nullopt, 90.0, error));
    EXPECT_EQ(error, "model two gives joint 2 (pitch) no speed limit (its URDF velocity is 0): give --max-speed DEG_PER_S");
    // 200 deg/s = 3.49 rad/s lowers nothing of yaw's 2 rad/s and is pitch's whole limit.
    const auto l = trajectory_limits(urdf_like(), 200.0, 90.0, error);
    ASSERT_TRUE(l);
    EXPECT_DOUBLE_EQ(l->max_speed[0], 2);
    EXPECT_DOUBLE_EQ(l->max_speed[1], arm::deg_to_rad(200));
    EXPECT_DOUBLE_EQ(l->max_accel[0], arm::deg_to_rad(90));
    EXPECT_DOUBLE_EQ(l->max_accel[1], arm::deg_to_rad(90));
}

}  // namespace
}  // namespace armcli
