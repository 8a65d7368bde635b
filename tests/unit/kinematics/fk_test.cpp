// Forward kinematics against the thesis's reference cases and against KDL, a peer library: a
// KDL chain built from the same DH rows (KDL::Frame::DH) must give the same pose on 10,000
// random configurations, to 1e-9 mm.
#include "arm/kinematics/fk.hpp"

#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <limits>
#include <random>

#include "arm/model/model.hpp"
#include "joint_degrees.hpp"

namespace arm {
namespace {

KDL::Chain kdl_chain(const Model& m) {
    KDL::Chain chain;
    for (const Joint& j : m.joints)
        chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                      KDL::Frame::DH(j.dh.a, j.dh.alpha, j.dh.d, j.dh.theta_offset)));
    return chain;
}

using test::deg;

TEST(Kinematics, ZeroPosesOfTheThesis) {
    // Thesis 3.3: FK(0) = (0, 0, 730) for the AI arm, (0, 0, 740) for the DC arm.
    EXPECT_LT((fk_position(*builtin_model("ai-arm"), JointVector::Zero(kThesisJointCount)) - Eigen::Vector3d(0, 0, 730)).norm(), 1e-12);
    EXPECT_LT((fk_position(*builtin_model("dc-arm"), JointVector::Zero(kThesisJointCount)) - Eigen::Vector3d(0, 0, 740)).norm(), 1e-12);
    EXPECT_TRUE(forward_kinematics(*builtin_model("dc-arm"), JointVector::Zero(kThesisJointCount)).linear().isIdentity(1e-15));
}

TEST(Kinematics, Table52BottlePose) {
    // Thesis Table 5.2 prints (36, 422, -58); docs/thesis-errata.md: (35.6, 421.8, -58.3) to
    // 0.1 mm.
    const Eigen::Vector3d p = fk_position(*builtin_model("dc-arm"), deg(40, 80, -110, -110, -30));
    EXPECT_NEAR(p.x(), 35.6, 0.05);
    EXPECT_NEAR(p.y(), 421.8, 0.05);
    EXPECT_NEAR(p.z(), -58.3, 0.05);
}

TEST(Kinematics, HandWorkedPoses) {
    const Model m = *builtin_model("ai-arm");
    // q4 = 90: the forearm along frame 3's x axis.
    EXPECT_LT((fk_position(m, deg(0, 0, 0, 90, 0)) - Eigen::Vector3d(410, 0, 320)).norm(), 1e-12);
    // q1 = 90 then q2 = 90: the straight arm along +y.
    EXPECT_LT((fk_position(m, deg(90, 90, 0, 0, 0)) - Eigen::Vector3d(0, 730, 0)).norm(), 1e-12);
    // q5 turns the tool about its approach only.
    const auto T = forward_kinematics(m, deg(10, 20, 30, 40, 0));
    const auto T5 = forward_kinematics(m, deg(10, 20, 30, 40, 77));
    EXPECT_LT((T.translation() - T5.translation()).norm(), 1e-12);
    EXPECT_LT((T.linear().col(2) - T5.linear().col(2)).norm(), 1e-15);
}

TEST(Kinematics, AgreesWithKdlOn10kRandomConfigurations) {
    std::mt19937_64 rng(1955);  // Denavit and Hartenberg's year
    std::uniform_real_distribution<double> angle(-2 * kPi, 2 * kPi);
    // The built-ins plus a user model with θ offsets.
    std::vector<Model> models = {*builtin_model("ai-arm"), *builtin_model("dc-arm")};
    Model off = *builtin_model("dc-arm");
    const double offsets[] = {0.3, -0.7, 1.1, 0.25, -2.0};
    for (int i = 0; i < kThesisJointCount; ++i) off.joints[i].dh.theta_offset = offsets[i];
    models.push_back(off);
    double worst_mm = 0, worst_rot = 0, worst_frame = 0;
    for (const Model& m : models) {
        const KDL::Chain chain = kdl_chain(m);
        KDL::ChainFkSolverPos_recursive solver(chain);
        KDL::JntArray jq(kThesisJointCount);
        for (int k = 0; k < 10000 / 3 + 1; ++k) {
            JointVector q(kThesisJointCount);
            for (int i = 0; i < kThesisJointCount; ++i) jq(i) = q[i] = angle(rng);
            KDL::Frame f;
            ASSERT_GE(solver.JntToCart(jq, f), 0);
            const Eigen::Isometry3d T = forward_kinematics(m, q);
            for (int r = 0; r < 3; ++r) {
                worst_mm = std::max(worst_mm, std::abs(T.translation()[r] - f.p(r)));
                for (int c = 0; c < 3; ++c)
                    worst_rot = std::max(worst_rot, std::abs(T.linear()(r, c) - f.M(r, c)));
            }
            worst_mm = std::max(worst_mm, (fk_position(m, q) - T.translation()).norm());
            // Every frame origin too (what arm-fk --frames prints).
            const auto origins = frame_origins(m, q);
            for (int s = 0; s < kThesisJointCount; ++s) {
                KDL::Frame fs;
                ASSERT_GE(solver.JntToCart(jq, fs, s + 1), 0);
                for (int r = 0; r < 3; ++r)
                    worst_frame = std::max(worst_frame, std::abs(origins[s + 1][r] - fs.p(r)));
            }
        }
    }
    EXPECT_LT(worst_mm, 1e-9);
    EXPECT_LT(worst_rot, 1e-12);
    EXPECT_LT(worst_frame, 1e-9);
}

}  // namespace
}  // namespace arm
