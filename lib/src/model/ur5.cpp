// Universal Robots UR5 as a built-in model: kinematics only (protocol none, no gripper).
//
// Sources: Universal Robots' published DH parameters for the UR5 (standard convention; d1 =
// 89.159, a2 = -425, a3 = -392.25, d4 = 109.15, d5 = 94.65, d6 = 82.3 mm; alpha = 90, 0, 0, 90,
// -90, 0 deg) and the UR5 technical specifications (CB3): every joint's working range ±360° and
// speed 180°/s.
#include "arm/base/units.hpp"
#include "model/builtin_arms.hpp"

namespace arm::detail {
namespace {

constexpr double kJointSpeedDegS = 180;  // UR5 technical specifications: every joint
// armkit's choice (UR publishes no joint acceleration limit): full speed in 0.5 s.
constexpr double kMaxAccelDegS2 = 360;
constexpr double kRangeDeg = 360;        // ±360° on every joint

}  // namespace

Model make_ur5() {
    Model m;
    m.name = "ur5";
    m.description = "Universal Robots UR5: six revolute joints, UR's published DH table; kinematics only";
    m.protocol = Protocol::none;
    m.convention = DhConvention::standard;
    m.has_gripper = false;
    const char* names[] = {"base", "shoulder", "elbow", "wrist-1", "wrist-2", "wrist-3"};
    const double alpha_deg[] = {90, 0, 0, 90, -90, 0};
    const double a_mm[] = {0, -425, -392.25, 0, 0, 0};
    const double d_mm[] = {89.159, 0, 0, 109.15, 94.65, 82.3};
    for (int i = 0; i < 6; ++i) {
        Joint j;
        j.name = names[i];
        j.dh = {deg_to_rad(alpha_deg[i]), a_mm[i], d_mm[i], 0};
        j.min = deg_to_rad(-kRangeDeg);
        j.max = deg_to_rad(kRangeDeg);
        j.max_speed = deg_to_rad(kJointSpeedDegS);
        j.max_accel = deg_to_rad(kMaxAccelDegS2);
        m.joints.push_back(j);
    }
    return m;
}

}  // namespace arm::detail
