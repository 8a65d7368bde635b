// A URDF file as a model (armcli::urdf_model, what arm-fk and arm-ik read for --model X.urdf
// --tip L): the model's FK, by both of its paths (forward_kinematics and chain_fk of
// chain_of_model), is kdl_parser's FK of the same file, on random configurations, with the chain
// starting at a link whose frame is neither the root's nor a DH frame (the base offset kept); a
// missing --tip names the leaf links; the model written as TOML (with its [base]) reads back to
// the same FK.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>

#include "arm/kinematics/fk.hpp"
#include "cli.hpp"
#include "kinematics/kdl_peer.hpp"

namespace arm {
namespace {

// A mount tilted and moved off the root (so the chain's base is no DH frame), tilted joint axes,
// a prismatic joint, a tool flange, and a branch (the camera) off the chain.
const char* const kArm = R"(<?xml version="1.0"?>
<robot name="tilted">
  <link name="world"/><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="flange"/><link name="camera"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0.3 -0.2 0.05" rpy="0.2 -0.4 0.9"/></joint>
  <joint name="yaw" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.01 0.02 0.1" rpy="0.1 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="3" effort="10"/></joint>
  <joint name="pitch" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.02 0.03 0.2" rpy="0.1 -0.2 0.3"/><axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" velocity="2" effort="10"/></joint>
  <joint name="slide" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0.05 0.1" rpy="0.4 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-0.05" upper="0.2" velocity="0.5" effort="100"/></joint>
  <joint name="tool" type="fixed"><parent link="l3"/><child link="flange"/>
    <origin xyz="0 0 0.08" rpy="3.0 0.5 0"/></joint>
  <joint name="cam" type="fixed"><parent link="l1"/><child link="camera"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/></joint>
</robot>)";

std::string written(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
}

double worst_against_kdl(const Model& m, const std::string& base, int configurations) {
    KDL::Tree tree;
    EXPECT_TRUE(kdl_parser::treeFromString(kArm, tree));
    KDL::Chain k;
    EXPECT_TRUE(tree.getChain(base, "flange", k));
    KDL::ChainFkSolverPos_recursive fk(k);
    const SerialChain c = chain_of_model(m);
    std::mt19937_64 rng(7);
    double worst = 0;
    for (int n = 0; n < configurations; ++n) {
        JointVector q(joint_count(m));
        for (int i = 0; i < q.size(); ++i)
            q[i] = std::uniform_real_distribution<double>(m.joints[static_cast<size_t>(i)].min,
                                                          m.joints[static_cast<size_t>(i)].max)(rng);
        KDL::Frame f;
        EXPECT_GE(fk.JntToCart(test::kdl_joints(c, q, 1e-3), f), 0);  // KDL in metres
        const Eigen::Isometry3d want = test::eigen_pose(f, 1e3);
        for (const Eigen::Isometry3d& got : {forward_kinematics(m, q), chain_fk(c, q)}) {
            worst = std::max(worst, (got.translation() - want.translation()).norm());
            worst = std::max(worst, 1e3 * (got.linear() - want.linear()).cwiseAbs().maxCoeff());
        }
        EXPECT_LE((fk_position(m, q) - want.translation()).norm(), 1e-9);
    }
    return worst;  // mm, or thousandths of a rotation entry
}

TEST(UrdfModel, FkIsKdlParsersFromTheRootAndFromALinkBelowIt) {
    const std::string path = written("tilted.urdf", kArm);
    const Model m = armcli::urdf_model(path, "", "flange");  // the root link, world
    EXPECT_EQ(m.name, "tilted");
    EXPECT_EQ(m.protocol, Protocol::none);
    EXPECT_FALSE(m.has_gripper);
    ASSERT_EQ(joint_count(m), 3);
    EXPECT_EQ(m.joints[2].type, JointType::prismatic);
    EXPECT_DOUBLE_EQ(m.joints[2].max, 200);  // 0.2 m
    EXPECT_EQ(m.joints[0].max_speed, 3);     // rad/s, as written
    EXPECT_FALSE(m.base.xyz.isZero());       // the mount: a base offset to keep
    EXPECT_LT(worst_against_kdl(m, "world", 3000), 1e-9);
    EXPECT_LT(worst_against_kdl(armcli::urdf_model(path, "base", "flange"), "base", 3000), 1e-9);

    // Written as a model file and read back: the same arm, its [base] kept. A URDF states no
    // acceleration limits, which a model file needs: the test gives them.
    Model with_accel = m;
    for (Joint& j : with_accel.joints) j.max_accel = 1;
    const Model back = parse_model_toml(model_to_toml(with_accel), "back.toml");
    JointVector q(3);
    q << 0.3, -0.7, 42;
    EXPECT_TRUE(forward_kinematics(back, q).isApprox(forward_kinematics(m, q), 1e-12));
    std::remove(path.c_str());
}

TEST(UrdfModel, NamesTheLeafLinksWhenNoTipIsGiven) {
    const std::string path = written("leaves.urdf", kArm);
    try {
        armcli::urdf_model(path, "", "");
        ADD_FAILURE() << "a URDF without --tip accepted";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("--tip LINK"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("camera, flange"), std::string::npos) << e.what();
    }
    EXPECT_THROW(armcli::urdf_model(path, "", "no-such-link"), ModelError);
    EXPECT_THROW(armcli::urdf_model(path + ".missing.urdf", "", "flange"), ModelError);
    std::remove(path.c_str());
}

// offset_of_transform inverts tool_transform, at the gimbal lock (pitch ±90 deg) too.
TEST(UrdfModel, FrameOffsetsRoundTrip) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int k = 0; k < 1000; ++k) {
        FrameOffset o;
        o.xyz = Eigen::Vector3d(angle(rng), angle(rng), angle(rng)) * 100;
        o.rpy = Eigen::Vector3d(angle(rng), k % 3 == 0 ? (k % 2 ? kPi / 2 : -kPi / 2) : angle(rng) / 2, angle(rng));
        const Eigen::Isometry3d t = tool_transform(o);
        const Eigen::Isometry3d back = tool_transform(offset_of_transform(t));
        EXPECT_LT((back.linear() - t.linear()).cwiseAbs().maxCoeff(), 1e-12) << k;
        EXPECT_LT((back.translation() - t.translation()).norm(), 1e-12) << k;
    }
}

}  // namespace
}  // namespace arm
