// Joint records in degrees, as the tests write the thesis's tables: deg(40, 80, -110, -110, -30).
#pragma once

#include "arm/base/units.hpp"
#include "arm/model/model.hpp"

namespace arm::test {

inline JointVector deg(double a, double b, double c, double d, double e) {
    JointVector q(kThesisJointCount);
    q << deg_to_rad(a), deg_to_rad(b), deg_to_rad(c), deg_to_rad(d), deg_to_rad(e);
    return q;
}

}  // namespace arm::test
