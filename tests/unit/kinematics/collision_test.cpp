#include "arm/kinematics/collision.hpp"

#include <gtest/gtest.h>

#include <random>

namespace arm {
namespace {

Obstacle box(Eigen::Vector3d lo, Eigen::Vector3d hi) { return {"box", Box{lo, hi}}; }

// Reference: the minimum over a dense sampling of the segment of the point-box distance,
// computed with per-axis clamping (the nearest point of a box is the clamped point).
double brute_force(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& bx) {
    double best = 1e300;
    const int n = 20000;
    for (int i = 0; i <= n; ++i) {
        Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / n);
        Eigen::Vector3d nearest = p.cwiseMax(bx.min).cwiseMin(bx.max);
        best = std::min(best, (p - nearest).norm());
    }
    return best;
}

TEST(Collision, SegmentBoxHandValues) {
    Obstacle o = box({0, 0, 0}, {10, 10, 10});
    // Parallel to the top face, 5 above it.
    EXPECT_NEAR(segment_distance({-20, 5, 15}, {30, 5, 15}, o), 5.0, 1e-9);
    // Through the box.
    EXPECT_NEAR(segment_distance({-20, 5, 5}, {30, 5, 5}, o), 0.0, 1e-12);
    // Beside the edge x = y = 10: distance to the edge is √(10² + 10²).
    EXPECT_NEAR(segment_distance({20, 20, -5}, {20, 20, 15}, o), std::sqrt(200.0), 1e-9);
    // Diagonal passing the corner (10, 10, 10): the nearest point is mid-segment.
    EXPECT_NEAR(segment_distance({30, 10, 10}, {10, 30, 10}, o), std::sqrt(200.0), 1e-9);
    // An end inside.
    EXPECT_EQ(segment_distance({5, 5, 5}, {50, 50, 50}, o), 0.0);
}

TEST(Collision, SegmentBoxMatchesDenseSampling) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-200, 200);
    Box bx{{-30, 10, -50}, {40, 90, 20}};
    Obstacle o{"b", bx};
    for (int i = 0; i < 300; ++i) {
        Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
        double ref = brute_force(a, b, bx);
        // The sampled reference overestimates by at most the sample spacing.
        EXPECT_NEAR(segment_distance(a, b, o), ref, (b - a).norm() / 20000.0 + 1e-9) << i;
        EXPECT_LE(segment_distance(a, b, o), ref + 1e-9) << i;
    }
}

TEST(Collision, HalfSpaceIsSignedAndMirrors) {
    Obstacle floor{"floor", HalfSpace{{0, 0, 100}, {0, 0, 1}}};  // solid below z = 100 (z up here)
    EXPECT_NEAR(segment_distance({0, 0, 0}, {0, 0, 50}, floor), 50.0, 1e-12);
    EXPECT_NEAR(segment_distance({0, 0, 0}, {0, 0, 130}, floor), -30.0, 1e-12);
    Obstacle m = mirrored_x({"b", Box{{10, 0, 0}, {20, 5, 5}}});
    EXPECT_EQ(std::get<Box>(m.shape).min, Eigen::Vector3d(-20, 0, 0));
    EXPECT_EQ(std::get<Box>(m.shape).max, Eigen::Vector3d(-10, 5, 5));
    Obstacle mp = mirrored_x({"p", HalfSpace{{5, 1, 2}, {1, 0, 0}}});
    EXPECT_EQ(std::get<HalfSpace>(mp.shape).point, Eigen::Vector3d(-5, 1, 2));
    EXPECT_EQ(std::get<HalfSpace>(mp.shape).normal, Eigen::Vector3d(-1, 0, 0));
}

TEST(Collision, LinksAreTheUpperArmAndTheForearm) {
    Model m = *builtin_model("dc-arm");
    auto links = link_segments(m, JointVector::Zero(kThesisJointCount));
    ASSERT_EQ(links.size(), 2u);
    EXPECT_EQ(link_name(m, links[0]), "upper arm");
    EXPECT_EQ(link_name(m, links[1]), "forearm");
    EXPECT_LT((links[0].b - Eigen::Vector3d(0, 0, 400)).norm(), 1e-9);  // d3 = 400
    EXPECT_LT((links[1].b - Eigen::Vector3d(0, 0, 740)).norm(), 1e-9);  // + d5 = 340
    // Table 5.2's pose: the links end at the FK frame origins.
    JointVector q(kThesisJointCount);
    q << deg_to_rad(40), deg_to_rad(80), deg_to_rad(-110), deg_to_rad(-110), deg_to_rad(-30);
    links = link_segments(m, q);
    auto origins = frame_origins(m, q);
    ASSERT_EQ(links.size(), 2u);
    EXPECT_LT((links[1].b - origins[5]).norm(), 1e-12);
    EXPECT_LT((links[0].b - origins[3]).norm(), 1e-12);
}

TEST(Collision, ClearanceNamesTheNearestLinkAndObstacle) {
    Model m = *builtin_model("dc-arm");
    // A box beside the forearm (z 600..700) 50 mm off the arm's line; the body plane far away.
    std::vector<Obstacle> obs = {{"body", HalfSpace{{0, -300, 0}, {0, -1, 0}}},
                                 {"shelf", Box{{-10, 50, 600}, {10, 80, 700}}}};
    Clearance c = arm_clearance(m, JointVector::Zero(kThesisJointCount), obs);
    EXPECT_NEAR(c.distance, 50.0, 1e-9);
    EXPECT_EQ(c.obstacle, 1);
    EXPECT_EQ(c.link, "forearm");
    EXPECT_FALSE(collides(c, 20));
    EXPECT_TRUE(collides(c, 60));
    EXPECT_EQ(arm_clearance(m, JointVector::Zero(kThesisJointCount), {}).obstacle, -1);
}

}  // namespace
}  // namespace arm
