// ROBOTIS OpenManipulator-X (RM-X52-TNM) as a built-in model.
//
// Sources, the ROBOTIS e-manual (repository ROBOTIS-GIT/emanual, read at commit 06844b47):
//   [spec] docs/en/platform/openmanipulator_x/specification.md: XM430-W350-T actuators, 4 DOF +
//          1 DOF gripper, joint speed 46 rpm, reach 380 mm.
//   [ctrl] docs/en/platform/openmanipulator_x/ros_controller_package.md: the controller's
//          "Manipulator Description" (each component's position relative to its parent [m], its
//          axis, id and limits [rad]), ids 11-14 for the joints and 15 for the gripper, Protocol
//          2.0, "default baud rate of dynamixel used in OpenManipulator is 1000000".
// The servo's facts (ticks per turn, centre, speed unit, reply delay) come from the registry's
// XM430-W350 (data/servos/XM430-W350.toml), not from here.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "arm/base/units.hpp"
#include "arm/registry/registry.hpp"
#include "model/builtin_arms.hpp"

namespace arm::detail {
namespace {

constexpr const char* kServo = "XM430-W350";

// [ctrl] relative positions [mm] (the page gives metres): joint1 to joint2 (0, 0, 0.058),
// joint2 to joint3 (0.024, 0, 0.128), joint3 to joint4 (0.124, 0, 0), joint4 to the gripper
// (0.130, 0, 0). Joint 1 turns about z, joints 2-4 about y.
constexpr double kJoint2HeightMm = 58;   // joint 1's frame to joint 2's axis, along joint 1's axis
constexpr double kLink2ForwardMm = 24;   // joint 2 to joint 3: forward ...
constexpr double kLink2UpMm = 128;       // ... and up, at q = 0
constexpr double kLink3Mm = 124;         // joint 3 to joint 4, forward at q = 0
constexpr double kToolMm = 130;          // joint 4 to the gripper's tool point

// [ctrl] joint limits [rad] as the controller prints them.
constexpr double kLimitsRad[4][2] = {{-3.142, 3.142}, {-2.050, 1.571}, {-1.571, 1.530}, {-1.800, 2.000}};
// [ctrl] the gripper: limit -0.010 .. 0.010 [m] of finger travel, coefficient -0.015 [m per rad
// of the gripper servo]: the servo turns 0.010 / 0.015 rad = 38.2 deg each way. The fingers'
// +10 mm end is open (servo -38.2 deg) and the -10 mm end closed: the controller's users open
// the gripper with a goal_tool_control position of 0.01 and close it with -0.01 (the scripts of
// awslego/open_manipulator, a fork of ROBOTIS's package:
// open_manipulator_controller/scripts/idol.old/idol6_pickitup.sh, "open gripper" 0.01, "close
// gripper" -0.01). The e-manual's quick start (_includes/en/platform/openmanipulator_x/quickstart/
// quickstart_dashing_basic_operation.md) asks for Current-based Position Control Mode on id 15,
// so that the fingers squeeze an object with limited current instead of stalling at full force.
constexpr double kGripperTravelM = 0.010;
constexpr double kGripperMPerRad = 0.015;
// [spec] Speed(Joint) 46 rpm = 276 deg/s.
constexpr double kJointRpm = 46;
// armkit's choice (no figure on the pages): full speed in 0.46 s; the XM430's profile
// acceleration reaches far higher (214.577 rpm^2 per unit), so it does not bind.
constexpr double kMaxAccelDegS2 = 600;

const registry::ServoModel& servo() {
    const registry::ServoModel* s = registry::find_servo(kServo);
    if (!s) throw ModelError("openmanipulator-x", 0, "servo", fmt::format("the registry has no {}", kServo));
    return *s;
}

double conversion(const registry::ServoModel& s, const char* key) {
    const auto it = s.conversion.find(key);
    if (it == s.conversion.end())
        throw ModelError("openmanipulator-x", 0, "servo",
                         fmt::format("the registry's {} has no conversion.{}", s.name, key));
    return it->second;
}

const registry::Register& reg(const registry::ServoModel& s, const char* name) {
    const registry::Register* r = s.find(name);
    if (!r) throw ModelError("openmanipulator-x", 0, "servo", fmt::format("the registry's {} has no {}", s.name, name));
    return *r;
}

// One XM430-W350 in position mode: raw = centre + ticks per degree x angle, within the position
// limit registers' range (0 .. 4,095: one turn), speeds in the velocity unit (0.229 rpm) up to
// the Velocity Limit the servo ships with.
Actuator xm430(int id) {
    const registry::ServoModel& s = servo();
    Actuator a;
    a.servo = s.name;
    a.devices = {{id, +1}};  // [ctrl] coefficient 1.000 on every joint: the servo's own sense
    a.units_per_degree = conversion(s, "position_span_ticks") / conversion(s, "position_span_deg");
    a.zero_units = conversion(s, "position_center");
    a.raw_min = static_cast<int>(reg(s, "min_position_limit").min);
    a.raw_max = static_cast<int>(reg(s, "max_position_limit").max);
    a.speed_units_per_deg_s = 1.0 / (conversion(s, "velocity_rpm_per_unit") * 6.0);  // 1 rpm = 6 deg/s
    a.speed_raw_max = static_cast<int>(reg(s, "velocity_limit").default_value.value_or(reg(s, "velocity_limit").max));
    return a;
}

// The page's limits held inside the servo's one turn: +3.142 rad would be raw 4,096.
void set_limits(Joint& j, double lo_rad, double hi_rad) {
    const BusDevice& d = j.actuator.devices.front();
    j.min = std::max(lo_rad, raw_to_angle(j.actuator, d, j.actuator.raw_min));
    j.max = std::min(hi_rad, raw_to_angle(j.actuator, d, j.actuator.raw_max));
}

}  // namespace

Model make_openmanipulator_x() {
    Model m;
    m.name = "openmanipulator-x";
    m.description =
        "ROBOTIS OpenManipulator-X (RM-X52-TNM): four XM430-W350 joints (ids 11-14) and a gripper "
        "(id 15) on Protocol 2.0; frame 0 is the controller's joint1 frame";
    m.protocol = Protocol::dynamixel2;
    m.convention = DhConvention::standard;
    // Standard DH. Joint 1 (about z) raises joint 2 by 58 mm; alpha1 = -90 deg turns z1 onto the
    // controller's +y, the axis of joints 2-4. Link 2 runs 24 mm forward and 128 mm up at q = 0:
    // a2 = hypot(24, 128) = 130.23 mm at theta offset -atan2(128, 24) = -79.38 deg from the
    // forward direction, and joint 3's theta offset +79.38 deg turns link 3 (124 mm) forward again.
    const double link2 = std::hypot(kLink2ForwardMm, kLink2UpMm);
    const double bend = std::atan2(kLink2UpMm, kLink2ForwardMm);
    const DhRow rows[4] = {{deg_to_rad(-90), 0, kJoint2HeightMm, 0},
                           {0, link2, 0, -bend},
                           {0, kLink3Mm, 0, bend},
                           {0, 0, 0, 0}};
    const char* names[] = {"joint1", "joint2", "joint3", "joint4"};
    for (int i = 0; i < 4; ++i) {
        Joint j;
        j.name = names[i];
        j.dh = rows[i];
        j.actuator = xm430(11 + i);  // [ctrl] ids 11, 12, 13, 14
        set_limits(j, kLimitsRad[i][0], kLimitsRad[i][1]);
        j.max_speed = deg_to_rad(kJointRpm * 6.0);
        j.max_accel = deg_to_rad(kMaxAccelDegS2);
        m.joints.push_back(j);
    }
    // The tool point 130 mm along link 4; Ry(90 deg) turns the tool's z (the approach axis the
    // numeric IK's position_approach task holds) onto link 4's direction.
    m.tool.xyz = Eigen::Vector3d(kToolMm, 0, 0);
    m.tool.rpy = Eigen::Vector3d(0, deg_to_rad(90), 0);
    const double travel = kGripperTravelM / kGripperMPerRad;  // [rad]
    m.has_gripper = true;
    m.gripper.name = "gripper";
    m.gripper.actuator = xm430(15);  // [ctrl] gripper id 15
    m.gripper.min = -travel;
    m.gripper.max = travel;
    m.gripper.open = -travel;
    m.gripper.close = travel;
    m.gripper.max_speed = deg_to_rad(kJointRpm * 6.0);
    m.serial.baud = 1000000;  // [ctrl]
    const registry::Register& delay = reg(servo(), "return_delay_time");
    m.serial.return_delay_us = registry::return_delay_us(servo(), delay.default_value.value_or(0)).value_or(0);
    return m;
}

}  // namespace arm::detail
