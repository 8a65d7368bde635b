// The limit test every part applies (limits.hpp): the first joint outside, NaN never inside.
#include "arm/model/limits.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "arm/base/units.hpp"
#include "joint_degrees.hpp"

namespace arm {
namespace {

using test::deg;

TEST(Limits, CheckNamesTheFirstJointOutside) {
    const Model m = *builtin_model("ai-arm");  // ±149 deg
    EXPECT_FALSE(first_joint_outside_limits(m, deg(149, -149, 0, 0, 0)));
    EXPECT_EQ(first_joint_outside_limits(m, deg(0, 150, 0, 160, 0)), 1);
    EXPECT_EQ(first_joint_outside_limits(m, deg(0, 0, 0, 0, -149.1)), 4);
    JointVector nan = JointVector::Zero(kThesisJointCount);
    nan[2] = std::nan("");
    EXPECT_EQ(first_joint_outside_limits(m, nan), 2);
}

}  // namespace
}  // namespace arm
