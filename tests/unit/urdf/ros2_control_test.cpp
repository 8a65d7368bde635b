// The <ros2_control> block (ros2_control.hpp): which models get one (Dynamixel servos, one a
// joint, in the servo's own sense) and which are refused with the joint and the reason named; the
// URDF holding the block is the same robot to kdl_parser (ROS's reader, a peer of chain_fk) and
// check_urdf still accepts it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>

#include "arm/kinematics/chain.hpp"
#include "arm/urdf/urdf.hpp"
#include "kinematics/kdl_peer.hpp"

namespace arm {
namespace {

Model omx() { return *builtin_model("openmanipulator-x"); }

bool names(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Ros2Control, DynamixelModelsOfOneServoAJointGetABlock) {
    EXPECT_EQ(ros2_control_problem(omx()), "");
    // A Protocol 1.0 arm of one servo a joint is accepted too (the plugin's driver speaks both).
    Model one = omx();
    one.protocol = Protocol::dynamixel1;
    EXPECT_EQ(ros2_control_problem(one), "");
}

TEST(Ros2Control, ModelsWithoutDynamixelServosOrWithAServoItCannotDriveAreRefused) {
    EXPECT_TRUE(names(ros2_control_problem(*builtin_model("ur5")), "model ur5 has no Dynamixel servos (protocol none)"));
    EXPECT_TRUE(names(ros2_control_problem(*builtin_model("dc-arm")), "(protocol dc)"));
    // ai-arm's shoulder is two RX-64 in tandem (ids 2 and 3): commanding one strains the other.
    EXPECT_TRUE(names(ros2_control_problem(*builtin_model("ai-arm")), "joint 2 (shoulder) of model ai-arm is driven by 2 servos in tandem"));
    Model mirrored = omx();
    mirrored.joints[2].actuator.devices[0].direction = -1;
    EXPECT_TRUE(names(ros2_control_problem(mirrored), "joint 3 (joint3) of model openmanipulator-x: servo 13 is mounted mirrored"));
    // 0..4095: the plugin's 0 rad is raw (0 + 4095 + 1) / 2 = 2048; a joint zero at 2000 is not.
    Model shifted = omx();
    shifted.joints[3].actuator.zero_units = 2000;
    EXPECT_TRUE(names(ros2_control_problem(shifted), "joint 4 (joint4) of model openmanipulator-x: servo 14 is at 0 deg at raw 2000, the plugin at its centre 2048"));
    EXPECT_EQ(ros2_control_xml(shifted, urdf_joint_names(chain_of_model(shifted)), "/dev/ttyUSB0"), "");
}

TEST(Ros2Control, TheUrdfWithTheBlockIsTheSameRobotToKdlAndCheckUrdf) {
    const Model m = omx();
    const SerialChain c = chain_of_model(m);
    const std::string xml = urdf_of_chain(c, m.name, ros2_control_xml(m, urdf_joint_names(c), "/dev/tty<&>"));
    ASSERT_TRUE(names(xml, "<ros2_control name=\"openmanipulator-x\" type=\"system\">"));
    ASSERT_TRUE(names(xml, "/dev/tty&lt;&amp;&gt;"));  // the device escaped
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromString(xml, tree));
    KDL::Chain k;
    ASSERT_TRUE(tree.getChain("base_link", "tool", k));
    ASSERT_EQ(k.getNrOfJoints(), c.joints.size());
    KDL::ChainFkSolverPos_recursive fk(k);
    std::mt19937_64 rng(3);
    double worst_mm = 0;
    for (int n = 0; n < 1000; ++n) {
        ChainVector q(static_cast<Eigen::Index>(c.joints.size()));
        for (size_t i = 0; i < c.joints.size(); ++i)
            q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(c.joints[i].min, c.joints[i].max)(rng);
        KDL::Frame f;
        ASSERT_GE(fk.JntToCart(test::kdl_joints(c, q, 1e-3), f), 0);
        worst_mm = std::max(worst_mm, (test::eigen_pose(f, 1e3).translation() - chain_fk(c, q).translation()).norm());
    }
    EXPECT_LT(worst_mm, 1e-9);
    const std::string path = ::testing::TempDir() + "armkit_ros2_control.urdf";
    std::ofstream(path) << xml;
    EXPECT_EQ(std::system((std::string(ARM_CHECK_URDF) + " " + path + " > /dev/null").c_str()), 0);
}

}  // namespace
}  // namespace arm
