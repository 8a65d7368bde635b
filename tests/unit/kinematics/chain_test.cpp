// Serial chains (chain.hpp) against KDL, a peer library: random chains of 1 to 8 joints in both
// DH conventions, revolute and prismatic, with base and tool transforms; FK and the Jacobian
// must agree on 5,000 configurations. Also: the thesis arms' closed-form FK, UR5's pose at zero
// worked by hand from its published DH table, the Jacobian against finite differences of FK,
// and manipulability against the singular values.
#include "arm/kinematics/chain.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <random>

#include "arm/kinematics/fk.hpp"
#include "kdl_peer.hpp"
#include "ur5_chain.hpp"

namespace arm {
namespace {

using test::kdl_chain;
using test::ur5;

Eigen::Isometry3d random_pose(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.rotate(Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized());
    t.translation() = 100 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    return t;
}

SerialChain random_chain(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> angle(-kPi, kPi), length(-400, 400);
    std::uniform_int_distribution<int> count(1, kMaxChainJoints), coin(0, 3);
    SerialChain c;
    c.convention = coin(rng) % 2 ? DhConvention::standard : DhConvention::modified;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
        ChainJoint j;
        j.type = coin(rng) == 0 ? JointType::prismatic : JointType::revolute;
        j.dh = {angle(rng), length(rng), length(rng), angle(rng)};
        c.joints.push_back(j);
    }
    c.base = random_pose(rng);
    c.tool = random_pose(rng);
    return c;
}

ChainVector random_q(const SerialChain& c, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> angle(-2 * kPi, 2 * kPi), travel(-300, 300);
    ChainVector q(static_cast<Eigen::Index>(c.joints.size()));
    for (size_t i = 0; i < c.joints.size(); ++i)
        q[static_cast<Eigen::Index>(i)] = c.joints[i].type == JointType::revolute ? angle(rng) : travel(rng);
    return q;
}

TEST(Chain, FkAndJacobianAgreeWithKdlOn5000RandomConfigurations) {
    std::mt19937_64 rng(1989);  // Craig's edition
    double worst_mm = 0, worst_rot = 0, worst_jac = 0;
    int standard = 0, modified = 0, prismatic = 0;
    for (int k = 0; k < 500; ++k) {
        const SerialChain c = random_chain(rng);
        ASSERT_FALSE(chain_problem(c));
        (c.convention == DhConvention::standard ? standard : modified) += 1;
        for (const auto& j : c.joints) prismatic += j.type == JointType::prismatic;
        const KDL::Chain kc = kdl_chain(c);
        KDL::ChainFkSolverPos_recursive fk(kc);
        KDL::ChainJntToJacSolver jac(kc);
        const auto n = static_cast<unsigned>(c.joints.size());
        for (int s = 0; s < 10; ++s) {
            const ChainVector q = random_q(c, rng);
            KDL::JntArray jq(n);
            for (unsigned i = 0; i < n; ++i) jq(i) = q[i];
            KDL::Frame f;
            ASSERT_GE(fk.JntToCart(jq, f), 0);
            const Eigen::Isometry3d t = chain_fk(c, q);
            for (int r = 0; r < 3; ++r) {
                worst_mm = std::max(worst_mm, std::abs(t.translation()[r] - f.p[r]));
                for (int col = 0; col < 3; ++col) worst_rot = std::max(worst_rot, std::abs(t.linear()(r, col) - f.M(r, col)));
            }
            KDL::Jacobian kj(n);
            ASSERT_GE(jac.JntToJac(jq, kj), 0);
            Eigen::Isometry3d walked;
            const ChainJacobian j = chain_jacobian(c, q, &walked);
            ASSERT_EQ(j.cols(), static_cast<Eigen::Index>(n));
            // The pose the Jacobian's walk gives is FK's.
            ASSERT_LT((walked.matrix() - t.matrix()).cwiseAbs().maxCoeff(), 1e-9);
            for (int r = 0; r < 6; ++r)
                for (unsigned col = 0; col < n; ++col) worst_jac = std::max(worst_jac, std::abs(j(r, col) - kj(r, col)));
        }
    }
    EXPECT_GT(standard, 100);
    EXPECT_GT(modified, 100);
    EXPECT_GT(prismatic, 100);
    EXPECT_LT(worst_mm, 1e-9);
    EXPECT_LT(worst_rot, 1e-12);
    EXPECT_LT(worst_jac, 1e-9);
}

// Every chain the project ships (each built-in model's chain_of_model, the UR5 and the
// OpenManipulator-X among them), inside its limits, against KDL built from the same rows: 5,000
// configurations each.
TEST(Chain, EveryBuiltInChainAgreesWithKdlOn5000Configurations) {
    std::vector<std::pair<std::string, SerialChain>> chains;
    for (const std::string& name : builtin_model_names()) chains.emplace_back(name, chain_of_model(*builtin_model(name)));
    ASSERT_EQ(chains.size(), 5u);  // ai-arm, dc-arm, dc-arm-left, openmanipulator-x, ur5
    std::mt19937_64 rng(5000);
    for (const auto& [name, c] : chains) {
        const KDL::Chain kc = kdl_chain(c);
        KDL::ChainFkSolverPos_recursive fk(kc);
        double worst_mm = 0, worst_rot = 0;
        for (int k = 0; k < 5000; ++k) {
            ChainVector q(static_cast<Eigen::Index>(c.joints.size()));
            for (size_t i = 0; i < c.joints.size(); ++i)
                q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(c.joints[i].min, c.joints[i].max)(rng);
            KDL::Frame f;
            ASSERT_GE(fk.JntToCart(test::kdl_joints(c, q), f), 0);
            const Eigen::Isometry3d t = chain_fk(c, q), peer = test::eigen_pose(f);
            worst_mm = std::max(worst_mm, (t.translation() - peer.translation()).norm());
            worst_rot = std::max(worst_rot, (t.linear() - peer.linear()).cwiseAbs().maxCoeff());
        }
        EXPECT_LT(worst_mm, 1e-9) << name;
        EXPECT_LT(worst_rot, 1e-12) << name;
    }
}

TEST(Chain, ThesisArmsAgreeWithTheirClosedForm) {
    std::mt19937_64 rng(2011);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (const char* name : {"ai-arm", "dc-arm", "dc-arm-left"}) {
        const Model m = *builtin_model(name);
        const SerialChain c = chain_of_model(m);
        ASSERT_EQ(c.joints.size(), static_cast<size_t>(kThesisJointCount));
        for (int k = 0; k < 1000; ++k) {
            JointVector q(kThesisJointCount);
            for (int i = 0; i < kThesisJointCount; ++i) q[i] = angle(rng);
            const Eigen::Isometry3d closed = forward_kinematics(m, q);
            const Eigen::Isometry3d general = chain_fk(c, ChainVector(q));
            ASSERT_LT((closed.translation() - general.translation()).norm(), 1e-9) << name;
            ASSERT_LT((closed.linear() - general.linear()).norm(), 1e-12) << name;
        }
    }
}

TEST(Chain, Ur5AtZeroByHand) {
    // At q = 0 the upper arm and forearm lie along x (a2 + a3), the wrist offsets d4 and d6 along
    // -y, and d5 points down from the shoulder height d1.
    const Eigen::Vector3d p = chain_fk(ur5(), ChainVector::Zero(6)).translation();
    EXPECT_NEAR(p.x(), -425 - 392.25, 1e-9);
    EXPECT_NEAR(p.y(), -(109.15 + 82.3), 1e-9);
    EXPECT_NEAR(p.z(), 89.159 - 94.65, 1e-9);
}

TEST(Chain, JacobianIsTheDerivativeOfFk) {
    std::mt19937_64 rng(7);
    const double h = 1e-6;
    for (int k = 0; k < 200; ++k) {
        const SerialChain c = random_chain(rng);
        const ChainVector q = random_q(c, rng);
        const ChainJacobian j = chain_jacobian(c, q);
        for (Eigen::Index i = 0; i < q.size(); ++i) {
            ChainVector up = q, down = q;
            up[i] += h;
            down[i] -= h;
            const Eigen::Isometry3d tu = chain_fk(c, up), td = chain_fk(c, down);
            const Eigen::Vector3d v = (tu.translation() - td.translation()) / (2 * h);
            ASSERT_LT((v - j.block<3, 1>(0, i)).norm(), 1e-4 * (1 + v.norm())) << k;
            // ω from the rotation's change: R' Rᵀ = [ω]x.
            const Eigen::Matrix3d dr = (tu.linear() - td.linear()) / (2 * h) * chain_fk(c, q).linear().transpose();
            const Eigen::Vector3d w(dr(2, 1), dr(0, 2), dr(1, 0));
            ASSERT_LT((w - j.block<3, 1>(3, i)).norm(), 1e-6) << k;
        }
    }
}

TEST(Chain, ManipulabilityIsTheProductOfSingularValuesAndVanishesAtASingularity) {
    const SerialChain c = ur5();
    ChainVector q(6);
    q << 0.3, -1.1, 1.4, -0.7, 0.9, 0.2;
    const ChainJacobian j = chain_jacobian(c, q);
    const Eigen::MatrixXd dense = j;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(dense);
    EXPECT_NEAR(manipulability(j), svd.singularValues().prod(), 1e-9 * svd.singularValues().prod());
    EXPECT_GT(manipulability(j), 0);
    // q5 = 0 lines the first and last wrist axes up: a wrist singularity.
    q[4] = 0;
    EXPECT_LT(manipulability(chain_jacobian(c, q)), 1e-9 * manipulability(j));
}

TEST(Chain, ProblemsAreNamed) {
    SerialChain c;
    EXPECT_NE(chain_problem(c)->find("1 to 8 joints, not 0"), std::string::npos);
    c = ur5();
    c.joints.resize(9, c.joints[0]);
    EXPECT_NE(chain_problem(c)->find("not 9"), std::string::npos);
    c = ur5();
    c.joints[2].dh.a = std::nan("");
    EXPECT_NE(chain_problem(c)->find("joint 3"), std::string::npos);
    c = ur5();
    c.joints[0].min = 1;
    c.joints[0].max = -1;
    EXPECT_NE(chain_problem(c)->find("limits"), std::string::npos);
    c = ur5();
    c.tool.translation().x() = INFINITY;
    EXPECT_TRUE(chain_problem(c));
    EXPECT_FALSE(chain_problem(ur5()));
}

}  // namespace
}  // namespace arm
