// The calibration fits (calibration_fit.hpp): a known transform recovered from noisy pairs,
// exact pairs fitted exactly, degenerate sets rejected, joint offsets recovered across the wrap.
#include "arm/kinematics/calibration_fit.hpp"

#include <gtest/gtest.h>

#include <random>

#include "arm/base/units.hpp"

namespace arm {
namespace {

Eigen::Isometry3d known_transform() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(120.0, -45.0, 310.0);
    return T;
}

TEST(CalibrationFit, RecoversAKnownTransformFrom20NoisyPairs) {
    std::mt19937 rng(20110701);
    std::uniform_real_distribution<double> box(-300, 300);
    const double sigma = 0.5;  // mm, per axis, on the base points (FK of a touched marker)
    std::normal_distribution<double> noise(0, sigma);
    const Eigen::Isometry3d T = known_transform();
    std::vector<Eigen::Vector3d> cam, base;
    for (int i = 0; i < 20; ++i) {
        Eigen::Vector3d c(box(rng), box(rng), 400 + box(rng));
        cam.push_back(c);
        base.push_back(T * c + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
    RigidFit fit = fit_rigid_transform(cam, base);
    ASSERT_EQ(fit.status, FitStatus::ok) << fit.message;
    ASSERT_EQ(fit.residuals.size(), 20u);
    // Residual RMS of a 6-parameter fit to 60 coordinates with noise σ each: σ √3 √(1 - 6/60).
    const double expected = sigma * std::sqrt(3.0) * std::sqrt(1.0 - 6.0 / 60.0);
    EXPECT_GT(fit.rms, 0.6 * expected);
    EXPECT_LT(fit.rms, 1.4 * expected);
    const Eigen::AngleAxisd err(T.linear().transpose() * fit.transform.linear());
    EXPECT_LT(rad_to_deg(std::abs(err.angle())), 0.2);
    EXPECT_LT((fit.transform.translation() - T.translation()).norm(), 2.0);
    EXPECT_NEAR(fit.transform.linear().determinant(), 1.0, 1e-12);
}

TEST(CalibrationFit, ExactPairsFitExactlyEvenCoplanar) {
    const Eigen::Isometry3d T = known_transform();
    std::vector<Eigen::Vector3d> cam = {{0, 0, 400}, {100, 0, 400}, {0, 100, 400}};
    std::vector<Eigen::Vector3d> base;
    for (auto& c : cam) base.push_back(T * c);
    RigidFit fit = fit_rigid_transform(cam, base);
    ASSERT_EQ(fit.status, FitStatus::ok) << fit.message;
    EXPECT_LT(fit.rms, 1e-9);
    EXPECT_LT((fit.transform.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(CalibrationFit, RejectsDegenerateSets) {
    const Eigen::Isometry3d T = known_transform();
    auto pairs = [&](std::vector<Eigen::Vector3d> cam) {
        std::vector<Eigen::Vector3d> base;
        for (auto& c : cam) base.push_back(T * c);
        return fit_rigid_transform(cam, base);
    };
    // Collinear: the rotation about the line is free.
    RigidFit f = pairs({{0, 0, 0}, {10, 10, 10}, {20, 20, 20}, {35, 35, 35}});
    EXPECT_EQ(f.status, FitStatus::degenerate);
    EXPECT_NE(f.message.find("collinear"), std::string::npos) << f.message;
    // Nearly collinear (0.1 mm off a 300 mm line) is still rejected at the 1 mm default.
    f = pairs({{0, 0, 0}, {100, 0, 0.1}, {200, 0.1, 0}, {300, 0, 0}});
    EXPECT_EQ(f.status, FitStatus::degenerate);
    // Coincident points.
    f = pairs({{5, 5, 5}, {5, 5, 5}, {5, 5, 5}});
    EXPECT_EQ(f.status, FitStatus::degenerate);
    f = pairs({{0, 0, 0}, {1, 0, 0}});
    EXPECT_EQ(f.status, FitStatus::too_few);
    f = fit_rigid_transform({{0, 0, 0}, {100, 0, 0}, {0, 100, 0}}, {{0, 0, 0}, {100, 0, 0}});
    EXPECT_EQ(f.status, FitStatus::mismatched);
    // Camera points fine, base points collinear: inconsistent pairs, also rejected.
    f = fit_rigid_transform({{0, 0, 0}, {100, 0, 0}, {0, 100, 0}}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
    EXPECT_EQ(f.status, FitStatus::degenerate);
    EXPECT_NEAR(line_spread({{0, 0, 0}, {3, 0, 0}, {0, 3, 0}, {3, 3, 0}}), 1.5, 1e-12);
}

TEST(JointOffsets, RecoversOffsetsIncludingNearTheWrap) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    std::normal_distribution<double> noise(0, deg_to_rad(0.1));
    JointVector offset(kThesisJointCount);
    offset << deg_to_rad(2.5), deg_to_rad(-1.0), deg_to_rad(0.0), deg_to_rad(179.9), deg_to_rad(-3.0);
    std::vector<JointVector> cmd, meas;
    for (int i = 0; i < 50; ++i) {
        JointVector c(kThesisJointCount), m(kThesisJointCount);
        for (int j = 0; j < kThesisJointCount; ++j) {
            c[j] = angle(rng);
            m[j] = std::remainder(c[j] + offset[j] + noise(rng), 2 * kPi);
        }
        cmd.push_back(c);
        meas.push_back(m);
    }
    JointOffsetFit fit = fit_joint_offsets(cmd, meas);
    ASSERT_TRUE(fit.ok) << fit.message;
    EXPECT_EQ(fit.samples, 50);
    for (int j = 0; j < kThesisJointCount; ++j) {
        EXPECT_NEAR(std::remainder(fit.offset[j] - offset[j], 2 * kPi), 0.0, deg_to_rad(0.05)) << j;
        EXPECT_NEAR(fit.rms_residual[j], deg_to_rad(0.1), deg_to_rad(0.04)) << j;
    }
    EXPECT_FALSE(fit_joint_offsets({}, {}).ok);
    EXPECT_FALSE(fit_joint_offsets(cmd, {}).ok);
}

}  // namespace
}  // namespace arm
