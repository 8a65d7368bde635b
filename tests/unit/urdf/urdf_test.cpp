// URDF in and out (urdf_read.hpp, urdf_write.hpp), against kdl_parser (ROS's URDF-to-KDL reader,
// a peer that parses the same text independently of chain_from_urdf) and check_urdf (urdfdom's
// validator): a chain written as a URDF has chain_fk's tool pose in KDL and after reading it back
// (5,000 random configurations per chain: the UR5, every built-in model, random chains of both
// DH conventions with prismatic joints); a hand-written URDF with fixed joints, tilted axes, a
// continuous and a prismatic joint reads into a chain with kdl_parser's FK and the URDF's limits;
// bad descriptions are refused with the joint or link named.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>

#include "arm/kinematics/chain.hpp"
#include "arm/model/model.hpp"
#include "arm/urdf/urdf.hpp"
#include "kinematics/kdl_peer.hpp"
#include "kinematics/ur5_chain.hpp"

namespace arm {
namespace {

constexpr double kMetre = 1e-3;  // KDL from a URDF works in metres

ChainVector random_inside(const SerialChain& c, std::mt19937_64& rng) {
    ChainVector q(static_cast<Eigen::Index>(c.joints.size()));
    for (size_t i = 0; i < c.joints.size(); ++i)
        q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(c.joints[i].min, c.joints[i].max)(rng);
    return q;
}

// The chain kdl_parser reads from `xml`, base to tip.
KDL::Chain kdl_from_urdf(const std::string& xml, const std::string& base, const std::string& tip) {
    KDL::Tree tree;
    EXPECT_TRUE(kdl_parser::treeFromString(xml, tree));
    KDL::Chain chain;
    EXPECT_TRUE(tree.getChain(base, tip, chain));
    return chain;
}

struct Worst {
    double mm = 0, rot = 0;
    void add(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
        mm = std::max(mm, (a.translation() - b.translation()).norm());
        rot = std::max(rot, (a.linear() - b.linear()).cwiseAbs().maxCoeff());
    }
};

// chain_fk of `c` against KDL's FK of `k` (q in KDL's units: prismatic joints in metres) and,
// when given, against chain_fk of `other` (the same joints read back).
Worst compare(const SerialChain& c, const KDL::Chain& k, const SerialChain* other, int configurations, uint64_t seed) {
    EXPECT_EQ(k.getNrOfJoints(), c.joints.size());
    KDL::ChainFkSolverPos_recursive fk(k);
    std::mt19937_64 rng(seed);
    Worst w;
    for (int n = 0; n < configurations; ++n) {
        const ChainVector q = random_inside(c, rng);
        KDL::Frame f;
        EXPECT_GE(fk.JntToCart(test::kdl_joints(c, q, kMetre), f), 0);
        const Eigen::Isometry3d t = chain_fk(c, q);
        w.add(t, test::eigen_pose(f, 1 / kMetre));
        if (other) w.add(t, chain_fk(*other, q));
    }
    return w;
}

std::vector<std::pair<std::string, SerialChain>> shipped_chains() {
    std::vector<std::pair<std::string, SerialChain>> chains;  // ur5 is a built-in
    for (const std::string& name : builtin_model_names()) chains.emplace_back(name, chain_of_model(*builtin_model(name)));
    return chains;
}

TEST(Urdf, WrittenChainsHaveTheSameFkInKdlAndReadBack) {
    for (const auto& [name, c] : shipped_chains()) {
        const std::string xml = urdf_of_chain(c, name);
        const SerialChain back = chain_from_urdf(xml, "base_link", "tool", name);
        const Worst w = compare(c, kdl_from_urdf(xml, "base_link", "tool"), &back, 5000, 15);
        EXPECT_LT(w.mm, 1e-9) << name;  // lengths in mm
        EXPECT_LT(w.rot, 1e-12) << name;
        for (size_t i = 0; i < c.joints.size(); ++i) {
            EXPECT_NEAR(back.joints[i].min, c.joints[i].min, 1e-12) << name;
            EXPECT_NEAR(back.joints[i].max, c.joints[i].max, 1e-12) << name;
            EXPECT_NEAR(back.joints[i].max_velocity, c.joints[i].max_velocity, 1e-12) << name;
        }
    }
}

SerialChain random_chain(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> angle(-kPi, kPi), length(-400, 400), travel(-300, 300);
    std::uniform_int_distribution<int> count(1, kMaxChainJoints), coin(0, 3);
    SerialChain c;
    c.convention = coin(rng) % 2 ? DhConvention::standard : DhConvention::modified;
    for (int i = 0, n = count(rng); i < n; ++i) {
        ChainJoint j;
        j.type = coin(rng) == 0 ? JointType::prismatic : JointType::revolute;
        j.dh = {angle(rng), length(rng), length(rng), angle(rng)};
        // Every kind of neighbour: some axes parallel (α 0) and some meeting (a 0).
        if (coin(rng) == 0) j.dh.alpha = 0;
        if (coin(rng) == 0) j.dh.a = 0;
        j.min = j.type == JointType::prismatic ? -std::abs(travel(rng)) : -kPi;
        j.max = j.type == JointType::prismatic ? std::abs(travel(rng)) : kPi;
        j.max_velocity = std::abs(length(rng));
        c.joints.push_back(j);
    }
    c.base.rotate(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(1, 2, 3).normalized()));
    c.base.translation() = Eigen::Vector3d(length(rng), length(rng), length(rng));
    c.tool.rotate(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(-2, 1, 1).normalized()));
    c.tool.translation() = Eigen::Vector3d(length(rng), length(rng), length(rng));
    return c;
}

TEST(Urdf, RandomChainsRoundTripWithKdlsFk) {
    std::mt19937_64 rng(2015);
    int prismatic = 0, modified = 0;
    Worst w;
    for (int k = 0; k < 200; ++k) {
        const SerialChain c = random_chain(rng);
        for (const ChainJoint& j : c.joints) prismatic += j.type == JointType::prismatic;
        modified += c.convention == DhConvention::modified;
        const std::string xml = urdf_of_chain(c, "random");
        const SerialChain back = chain_from_urdf(xml, "base_link", "tool", "random");
        const Worst one = compare(c, kdl_from_urdf(xml, "base_link", "tool"), &back, 25, k);
        w.mm = std::max(w.mm, one.mm);
        w.rot = std::max(w.rot, one.rot);
    }
    EXPECT_GT(prismatic, 50);
    EXPECT_GT(modified, 50);
    EXPECT_LT(w.mm, 1e-8);
    EXPECT_LT(w.rot, 1e-11);
}

// A URDF as people write them: a fixed joint first, tilted and negative axes, an offset not
// along any axis, a continuous joint, a prismatic joint, a fixed tool flange, and a branch (the
// camera) off the chain.
const char* const kHandWritten = R"(<?xml version="1.0"?>
<robot name="hand">
  <link name="world"/><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="l4"/><link name="flange"/><link name="camera"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0 0 0.5"/></joint>
  <joint name="yaw" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="2.5" velocity="3" effort="10"/></joint>
  <joint name="pitch" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.02 0.03 0.2" rpy="0.1 -0.2 0.3"/><axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" velocity="2" effort="10"/></joint>
  <joint name="spin" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/><axis xyz="1 1 0"/>
    <limit velocity="4" effort="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0.05 0.1" rpy="0.4 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-0.05" upper="0.2" velocity="0.5" effort="100"/></joint>
  <joint name="tool" type="fixed"><parent link="l4"/><child link="flange"/>
    <origin xyz="0 0 0.08" rpy="3.14159 0 0"/></joint>
  <joint name="cam" type="fixed"><parent link="l2"/><child link="camera"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/></joint>
</robot>)";

TEST(Urdf, AHandWrittenUrdfReadsWithKdlParsersFkAndItsLimits) {
    const SerialChain c = chain_from_urdf(kHandWritten, "world", "flange", "hand.urdf");
    ASSERT_EQ(c.joints.size(), 4u);  // the fixed joints folded in, the camera's branch left out
    const Worst w = compare(c, kdl_from_urdf(kHandWritten, "world", "flange"), nullptr, 5000, 4);
    EXPECT_LT(w.mm, 1e-9);
    EXPECT_LT(w.rot, 1e-12);
    EXPECT_EQ(c.joints[0].name, "yaw");
    EXPECT_EQ(c.joints[0].min, -1.5);  // rad, as written
    EXPECT_EQ(c.joints[0].max, 2.5);
    EXPECT_EQ(c.joints[0].max_velocity, 3);
    EXPECT_EQ(c.joints[2].min, -kContinuousJointRange);  // continuous: one whole turn
    EXPECT_EQ(c.joints[2].max, kContinuousJointRange);
    EXPECT_EQ(c.joints[3].type, JointType::prismatic);
    EXPECT_DOUBLE_EQ(c.joints[3].min, -50);  // -0.05 m
    EXPECT_DOUBLE_EQ(c.joints[3].max, 200);  // 0.2 m
    EXPECT_DOUBLE_EQ(c.joints[3].max_velocity, 500);  // 0.5 m/s
    // A sub-chain: from l1 to l3 there are two moving joints.
    EXPECT_EQ(chain_from_urdf(kHandWritten, "l1", "l3", "hand.urdf").joints.size(), 2u);
}

std::string refusal(const std::string& xml, const std::string& base, const std::string& tip) {
    try {
        chain_from_urdf(xml, base, tip, "bad.urdf");
    } catch (const ModelError& e) {
        EXPECT_EQ(e.file(), "bad.urdf");
        return e.what();
    }
    return "accepted";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

TEST(Urdf, BadDescriptionsAreRefusedWithTheJointOrLinkNamed) {
    const std::string xml = kHandWritten;
    EXPECT_NE(refusal("<robot", "a", "b").find("not a URDF urdfdom accepts"), std::string::npos);
    EXPECT_NE(refusal(xml, "world", "gripper").find("no link named 'gripper'"), std::string::npos);
    EXPECT_NE(refusal(xml, "l3", "l1").find("link 'l1' is not below link 'l3'"), std::string::npos);
    EXPECT_NE(refusal(xml, "camera", "l2").find("not below"), std::string::npos);
    EXPECT_NE(refusal(replaced(xml, "\"continuous\"", "\"floating\""), "world", "flange").find("joint 'spin' is floating"),
              std::string::npos);
    EXPECT_NE(refusal(replaced(xml, "\"continuous\"", "\"planar\""), "world", "flange").find("joint 'spin' is planar"),
              std::string::npos);
    EXPECT_NE(refusal(replaced(xml, "<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"0 -1 0\"/><mimic joint=\"yaw\"/>"), "world",
                      "flange")
                  .find("joint 'pitch' mimics joint 'yaw'"),
              std::string::npos);
    EXPECT_NE(refusal(xml, "l3", "l3").find("0 moving joints from 'l3' to 'l3'"), std::string::npos);
}

// check_urdf (liburdfdom-tools) accepts what urdf_of_chain writes.
TEST(Urdf, CheckUrdfAcceptsEveryWrittenChain) {
    std::mt19937_64 rng(99);
    std::vector<std::pair<std::string, SerialChain>> chains = shipped_chains();
    for (int k = 0; k < 5; ++k) chains.emplace_back("random", random_chain(rng));
    const std::string path = ::testing::TempDir() + "armkit_check_urdf.urdf";
    for (const auto& [name, c] : chains) {
        std::ofstream(path) << urdf_of_chain(c, name);
        const std::string command = std::string(ARM_CHECK_URDF) + " " + path + " > /dev/null";
        EXPECT_EQ(std::system(command.c_str()), 0) << name << ": " << command;
    }
    // And it refuses a broken one, so that the check can fail.
    std::ofstream(path) << replaced(urdf_of_chain(test::ur5(), "ur5"), "<parent link=\"link_2\"/>", "<parent link=\"nowhere\"/>");
    EXPECT_NE(std::system((std::string(ARM_CHECK_URDF) + " " + path + " > /dev/null 2>&1").c_str()), 0);
}

}  // namespace
}  // namespace arm
