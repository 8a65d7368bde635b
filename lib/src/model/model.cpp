#include "arm/model/model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "arm/base/checked_int.hpp"
#include "arm/base/number_range.hpp"
#include "arm/base/units.hpp"
#include "arm/model/limits.hpp"
#include "arm/model/toml_file.hpp"
#include "arm/registry/registry.hpp"
#include "model/builtin_arms.hpp"
#include "model/field_ranges.hpp"
#include "model/toml_reader.hpp"

namespace arm {

std::string_view to_string(Protocol p) {
    switch (p) {
        case Protocol::dynamixel1: return "dynamixel1";
        case Protocol::dynamixel2: return "dynamixel2";
        case Protocol::dc: return "dc";
        case Protocol::none: return "none";
    }
    return "?";
}

ModelError::ModelError(std::string file, int line, std::string field, const std::string& what)
    : std::runtime_error(what), file_(std::move(file)), line_(line), field_(std::move(field)) {}

namespace {

// The joint structure armkit's closed-form IK is derived for (Table 3.1): twists of the five
// joints, and which link offsets must be zero (a spherical shoulder, an elbow, a forearm roll).
constexpr std::array<double, kThesisJointCount> kAlphaDeg = {-90, 90, -90, 90, 0};

// RX-64 (Table 2.1, ROBOTIS e-manual): 1024 positions over 300°, 0.111 rpm per speed unit.
constexpr double kRx64UnitsPerDeg = 1023.0 / 300.0;
constexpr double kRx64DegPerSPerSpeedUnit = 0.111 * 6.0;  // 0.111 rpm = 0.666 deg/s

Actuator rx64(std::vector<BusDevice> devices) {
    Actuator a;
    a.devices = std::move(devices);
    a.units_per_degree = kRx64UnitsPerDeg;
    a.zero_units = 512;  // centre of the 300° travel
    a.raw_min = 0;
    a.raw_max = 1023;
    a.speed_units_per_deg_s = 1.0 / kRx64DegPerSPerSpeedUnit;
    a.speed_raw_max = 1023;
    return a;
}

// Full joint speed of a DC joint [deg/s]: the motor's no-load speed through the gearhead. The
// DC protocol's SPEED 127 means this speed (docs/dc-protocol.md, armkit-protocols.7).
double dc_full_speed_deg_s(const DriveTrain& d) { return d.no_load_rpm / d.gear_ratio * 6.0; }

Actuator dc_actuator(int id, int direction, const DriveTrain& drive) {
    Actuator a;
    a.devices = {{id, direction}};
    a.units_per_degree = 2.0;  // 0.5° per unit
    a.zero_units = 360;
    a.raw_min = 0;
    a.raw_max = 720;
    a.speed_units_per_deg_s = 127.0 / dc_full_speed_deg_s(drive);
    a.speed_raw_max = 127;
    return a;
}

Joint make_joint(std::string name, int index, double d_mm, double limit_deg) {
    Joint j;
    j.name = std::move(name);
    j.dh = {deg_to_rad(kAlphaDeg[index]), 0.0, d_mm, 0.0};
    j.min = deg_to_rad(-limit_deg);
    j.max = deg_to_rad(limit_deg);
    return j;
}

Model make_ai_arm() {
    Model m;
    m.name = "ai-arm";
    m.description =
        "AI-Robot Arm (thesis 2.1): seven RX-64 servos, five joints and a gripper; the shoulder "
        "(joint 2) is driven by servos 2 and 3 in tandem, mounted mirrored";
    m.protocol = Protocol::dynamixel1;
    m.arm_id = 0;
    // Limits: the RX-64's 300° travel about its centre (±149° keeps the raw value in 0..1023).
    const char* names[] = {"base", "shoulder", "upper-arm", "elbow", "wrist"};
    const double d[] = {0, 0, 320, 0, 410};
    // Servo ids per joint; joint 2 is the tandem pair (the shoulder carries the whole arm).
    const std::vector<std::vector<BusDevice>> devices = {
        {{1, +1}}, {{2, +1}, {3, -1}}, {{4, +1}}, {{5, +1}}, {{6, +1}}};
    for (int i = 0; i < kThesisJointCount; ++i) {
        Joint j = make_joint(names[i], i, d[i], 149.0);
        // 0.157 s per 60° at 18 V (Table 2.1): 382 deg/s no-load.
        j.max_speed = deg_to_rad(382.0);
        j.max_accel = deg_to_rad(1000.0);
        j.actuator = rx64(devices[i]);
        m.joints.push_back(j);
    }
    m.gripper.name = "gripper";
    m.gripper.open = deg_to_rad(0);
    m.gripper.close = deg_to_rad(45);
    m.gripper.min = deg_to_rad(-10);
    m.gripper.max = deg_to_rad(90);
    m.gripper.max_speed = deg_to_rad(382.0);
    m.gripper.actuator = rx64({{7, +1}});
    m.serial.baud = 1000000;
    m.serial.return_delay_us = 500;  // RX-64 default Return Delay Time 250 × 2 µs
    return m;
}

// Table 2.3 of the thesis, one drive train per DC joint and the gripper.
const std::array<DriveTrain, kThesisJointCount + 1>& dc_drives() {
    static const std::array<DriveTrain, kThesisJointCount + 1> drives = {{
        {"3863H024C", 6700, 110, 415, "HEDS-5500", 500},
        {"3863H024C", 6700, 110, 246, "HEDS-5500", 500},
        {"3863A024C", 6700, 110, 160, "HEDS-5500", 500},
        {"2642W024CR", 6400, 28, 160, "HEDS-5500", 500},
        {"2342S024CR", 8500, 16, 246, "IE2-512", 512},
        {"2224U024SR", 7800, 5, 246, "IE2-512", 512},
    }};
    return drives;
}

Model make_dc_arm(bool left) {
    Model m;
    m.name = left ? "dc-arm-left" : "dc-arm";
    m.description =
        left ? "DC-Robot Arm, left arm (thesis 2.2): controllers 7-12, built as the mirror image "
               "of the right arm, so every joint turns the opposite way for the same angle"
             : "DC-Robot Arm, right arm (thesis 2.2): Faulhaber motors, one PIC18F4520 "
               "controller per joint, ids 1-5 for the joints and 6 for the gripper";
    m.protocol = Protocol::dc;
    m.arm_id = left ? 2 : 1;
    const int first_id = left ? 7 : 1;
    const int direction = left ? -1 : +1;
    const char* names[] = {"shoulder-pitch", "shoulder-roll", "shoulder-rotation", "elbow",
                           "wrist"};
    const double d[] = {0, 0, 400, 0, 340};  // thesis 2.2.4: upper arm 400, lower arm 340
    for (int i = 0; i < kThesisJointCount; ++i) {
        // ±175°: inside the protocol's 0..720 (±180°) with margin, and admits every experiment
        // pose of Tables 5.2 and 5.3 and all four solutions of the Table 5.2 pose.
        Joint j = make_joint(names[i], i, d[i], 175.0);
        j.drive = dc_drives()[i];
        j.max_speed = deg_to_rad(dc_full_speed_deg_s(j.drive));
        j.max_accel = deg_to_rad(300.0);
        j.actuator = dc_actuator(first_id + i, direction, j.drive);
        m.joints.push_back(j);
    }
    m.gripper.name = "gripper";
    m.gripper.drive = dc_drives()[kThesisJointCount];
    m.gripper.open = deg_to_rad(0);
    m.gripper.close = deg_to_rad(60);
    m.gripper.min = deg_to_rad(-10);
    m.gripper.max = deg_to_rad(90);
    m.gripper.max_speed = deg_to_rad(dc_full_speed_deg_s(m.gripper.drive));
    m.gripper.actuator = dc_actuator(first_id + kThesisJointCount, direction, m.gripper.drive);
    m.serial.baud = 115200;
    m.serial.return_delay_us = 0;
    return m;
}

// ---- TOML reading -------------------------------------------------------------------------

Actuator read_actuator(const TomlReader& r, const toml::node* n, const std::string& path) {
    const toml::table& t = r.table(n, path);
    r.only_keys(t,
                {"servo", "devices", "units_per_degree", "zero_units", "raw_range",
                 "speed_units_per_deg_s", "speed_raw_max"},
                path);
    Actuator a;
    if (auto v = t.get("servo")) a.servo = r.string(v, path + ".servo");
    const toml::node* devs = r.need(t, "devices", path + ".devices", n);
    auto arr = devs->as_array();
    if (!arr || arr->empty() || arr->size() > 2)
        r.fail(devs, path + ".devices", "must list one or two devices ({ id = N, direction = 1 })");
    for (size_t i = 0; i < arr->size(); ++i) {
        const std::string f = fmt::format("{}.devices[{}]", path, i);
        const toml::table& dt = r.table(arr->get(i), f);
        r.only_keys(dt, {"id", "direction"}, f);
        BusDevice d;
        d.id = r.integer(r.need(dt, "id", f + ".id", arr->get(i)), f + ".id", field_range::kDeviceId);
        d.direction = dt.get("direction") ? r.integer(dt.get("direction"), f + ".direction", field_range::kDirection) : 1;
        if (d.direction != 1 && d.direction != -1)
            r.fail(dt.get("direction"), f + ".direction", "must be 1 or -1");
        a.devices.push_back(d);
    }
    auto number = [&](std::string_view key, const NumberRange& range) {
        const std::string field = path + "." + std::string(key);
        return r.number(r.need(t, key, field, n), field, range);
    };
    a.units_per_degree = number("units_per_degree", field_range::kUnitsPerDegree);
    a.zero_units = number("zero_units", field_range::kRawUnits);
    auto [lo, hi] = r.range(r.need(t, "raw_range", path + ".raw_range", n), path + ".raw_range",
                            field_range::kRawUnits);
    // Within ±1e9 by the range, so the rounding fits an int.
    a.raw_min = checked_round<int>(lo).value_or(0);
    a.raw_max = checked_round<int>(hi).value_or(0);
    a.speed_units_per_deg_s = number("speed_units_per_deg_s", field_range::kSpeedUnitsPerDegS);
    a.speed_raw_max = r.integer(r.need(t, "speed_raw_max", path + ".speed_raw_max", n),
                                path + ".speed_raw_max", field_range::kSpeedRawMax);
    return a;
}

DriveTrain read_drive(const TomlReader& r, const toml::node* n, const std::string& path) {
    const toml::table& t = r.table(n, path);
    r.only_keys(t, {"motor", "no_load_rpm", "stall_torque_mnm", "gear_ratio", "encoder",
                    "encoder_cpr"},
                path);
    DriveTrain d;
    if (auto v = t.get("motor")) d.motor = r.string(v, path + ".motor");
    if (auto v = t.get("no_load_rpm"))
        d.no_load_rpm = r.number(v, path + ".no_load_rpm", field_range::kNoLoadRpm);
    if (auto v = t.get("stall_torque_mnm"))
        d.stall_torque_mnm = r.number(v, path + ".stall_torque_mnm", field_range::kStallTorqueMnm);
    d.gear_ratio = r.number(r.need(t, "gear_ratio", path + ".gear_ratio", n), path + ".gear_ratio",
                            field_range::kGearRatio);
    if (auto v = t.get("encoder")) d.encoder = r.string(v, path + ".encoder");
    d.encoder_cpr = r.integer(r.need(t, "encoder_cpr", path + ".encoder_cpr", n),
                              path + ".encoder_cpr", field_range::kEncoderCpr);
    return d;
}

// A field in degrees (an angle, or deg/s, deg/s² with their range), read in radians.
double read_degrees(const TomlReader& r, const toml::table& t, std::string_view key,
                    const std::string& path, const toml::node* parent,
                    const NumberRange& range = field_range::kAngleDeg) {
    const std::string field = path + "." + std::string(key);
    return deg_to_rad(r.number(r.need(t, key, field, parent), field, range));
}

DhRow read_dh(const TomlReader& r, const toml::node* n, const std::string& path) {
    const toml::table& dh = r.table(n, path);
    r.only_keys(dh, {"alpha_deg", "a_mm", "d_mm", "theta_offset_deg"}, path);
    DhRow row;
    row.alpha = read_degrees(r, dh, "alpha_deg", path, n);
    row.a = dh.get("a_mm") ? r.number(dh.get("a_mm"), path + ".a_mm", field_range::kLinkMm) : 0.0;
    row.d = r.number(r.need(dh, "d_mm", path + ".d_mm", n), path + ".d_mm", field_range::kLinkMm);
    row.theta_offset = dh.get("theta_offset_deg") ? read_degrees(r, dh, "theta_offset_deg", path, n) : 0.0;
    return row;
}

JointType read_joint_type(const TomlReader& r, const toml::node* n, const std::string& field) {
    const std::string v = r.string(n, field);
    if (v == "revolute") return JointType::revolute;
    if (v == "prismatic") return JointType::prismatic;
    r.fail(n, field, fmt::format("'{}' is not a joint type (revolute or prismatic)", v));
}

// A revolute joint's limits are in degrees (limits_deg, max_speed_deg_s, max_accel_deg_s2), a
// prismatic joint's in mm (limits_mm, max_speed_mm_s, max_accel_mm_s2).
void read_joint_limits(const TomlReader& r, const toml::table& t, const std::string& path,
                       const toml::node* node, Joint& j) {
    const bool mm = j.type == JointType::prismatic;
    const std::string limits = mm ? "limits_mm" : "limits_deg";
    const double scale = mm ? 1.0 : deg_to_rad(1.0);
    auto [lo, hi] = r.range(r.need(t, limits, path + "." + limits, node), path + "." + limits,
                            mm ? field_range::kTravelMm : field_range::kAngleDeg);
    j.min = lo * scale;
    j.max = hi * scale;
    auto number = [&](const std::string& key, const NumberRange& range) {
        const std::string field = path + "." + key;
        return r.number(r.need(t, key, field, node), field, range) * scale;
    };
    j.max_speed = mm ? number("max_speed_mm_s", field_range::kMaxSpeedMmS)
                     : number("max_speed_deg_s", field_range::kMaxSpeedDegS);
    j.max_accel = mm ? number("max_accel_mm_s2", field_range::kMaxAccelMmS2)
                     : number("max_accel_deg_s2", field_range::kMaxAccelDegS2);
}

// `bus`: the model talks to a bus, so each joint names its actuator (a kinematics-only model,
// protocol "none", has none).
Joint read_joint(const TomlReader& r, const toml::node* node, const std::string& path, bool bus) {
    const toml::table& t = r.table(node, path);
    Joint j;
    if (auto v = t.get("type")) j.type = read_joint_type(r, v, path + ".type");
    if (j.type == JointType::prismatic)
        r.only_keys(t, {"name", "type", "dh", "limits_mm", "max_speed_mm_s", "max_accel_mm_s2",
                        "actuator", "drive"},
                    path);
    else
        r.only_keys(t, {"name", "type", "dh", "limits_deg", "max_speed_deg_s", "max_accel_deg_s2",
                        "actuator", "drive"},
                    path);
    j.name = r.string(r.need(t, "name", path + ".name", node), path + ".name");
    j.dh = read_dh(r, r.need(t, "dh", path + ".dh", node), path + ".dh");
    read_joint_limits(r, t, path, node, j);
    if (bus || t.get("actuator"))
        j.actuator = read_actuator(r, r.need(t, "actuator", path + ".actuator", node), path + ".actuator");
    if (auto dn = t.get("drive")) j.drive = read_drive(r, dn, path + ".drive");
    return j;
}

Gripper read_gripper(const TomlReader& r, const toml::node* gn, bool bus) {
    const std::string path = "gripper";
    const toml::table& g = r.table(gn, path);
    r.only_keys(g, {"name", "open_deg", "close_deg", "limits_deg", "max_speed_deg_s", "actuator",
                    "drive"},
                path);
    Gripper gripper;
    if (auto v = g.get("name")) gripper.name = r.string(v, "gripper.name");
    gripper.open = read_degrees(r, g, "open_deg", path, gn);
    gripper.close = read_degrees(r, g, "close_deg", path, gn);
    auto [lo, hi] = r.range(r.need(g, "limits_deg", "gripper.limits_deg", gn), "gripper.limits_deg",
                            field_range::kAngleDeg);
    gripper.min = deg_to_rad(lo);
    gripper.max = deg_to_rad(hi);
    gripper.max_speed = read_degrees(r, g, "max_speed_deg_s", path, gn, field_range::kMaxSpeedDegS);
    if (bus || g.get("actuator"))
        gripper.actuator = read_actuator(r, r.need(g, "actuator", "gripper.actuator", gn), "gripper.actuator");
    if (auto dn = g.get("drive")) gripper.drive = read_drive(r, dn, "gripper.drive");
    return gripper;
}

Protocol read_protocol(const TomlReader& r, const toml::node* proto) {
    const std::string p = r.string(proto, "protocol");
    if (p == "dynamixel1") return Protocol::dynamixel1;
    if (p == "dynamixel2") return Protocol::dynamixel2;
    if (p == "dc") return Protocol::dc;
    if (p == "none") return Protocol::none;
    r.fail(proto, "protocol",
           fmt::format("'{}' is not a protocol (dynamixel1, dynamixel2, dc, or none: kinematics only)", p));
}

DhConvention read_convention(const TomlReader& r, const toml::node* n) {
    const std::string v = r.string(n, "dh_convention");
    if (v == "standard") return DhConvention::standard;
    if (v == "modified") return DhConvention::modified;
    r.fail(n, "dh_convention", fmt::format("'{}' is not a DH convention (standard or modified)", v));
}

Eigen::Vector3d read_triple(const TomlReader& r, const toml::table& t, std::string_view key,
                            const std::string& field, const NumberRange& range) {
    const toml::node* n = t.get(key);
    if (!n) return Eigen::Vector3d::Zero();
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) r.fail(n, field, "must be a list of three numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i)
        v[i] = r.number(a->get(static_cast<size_t>(i)), fmt::format("{}[{}]", field, i), range);
    return v;
}

// [tool] or [base]: xyz_mm and rpy_deg.
FrameOffset read_offset(const TomlReader& r, const toml::node* n, const std::string& key) {
    const toml::table& t = r.table(n, key);
    r.only_keys(t, {"xyz_mm", "rpy_deg"}, key);
    FrameOffset offset;
    offset.xyz = read_triple(r, t, "xyz_mm", key + ".xyz_mm", field_range::kLinkMm);
    offset.rpy = read_triple(r, t, "rpy_deg", key + ".rpy_deg", field_range::kAngleDeg) * deg_to_rad(1.0);
    return offset;
}

Model read_model(const TomlReader& r, const toml::table& root) {
    r.only_keys(root, {"name", "description", "protocol", "arm_id", "dh_convention", "serial",
                       "base", "tool", "joint", "gripper"},
                "");
    Model m;
    m.name = r.string(r.need(root, "name", "name", nullptr), "name");
    if (auto v = root.get("description")) m.description = r.string(v, "description");
    m.protocol = read_protocol(r, r.need(root, "protocol", "protocol", nullptr));
    if (auto v = root.get("arm_id")) m.arm_id = r.integer(v, "arm_id", field_range::kArmId);
    if (auto v = root.get("dh_convention")) m.convention = read_convention(r, v);
    if (auto v = root.get("base")) m.base = read_offset(r, v, "base");
    if (auto v = root.get("tool")) m.tool = read_offset(r, v, "tool");
    const bool bus = m.protocol != Protocol::none;
    if (auto v = root.get("serial")) {
        const toml::table& s = r.table(v, "serial");
        r.only_keys(s, {"baud", "return_delay_us"}, "serial");
        if (auto b = s.get("baud")) m.serial.baud = r.integer(b, "serial.baud", field_range::kBaud);
        if (auto d = s.get("return_delay_us"))
            m.serial.return_delay_us = r.number(d, "serial.return_delay_us", field_range::kReturnDelayUs);
    }
    const toml::node* jn = r.need(root, "joint", "joint", nullptr);
    auto joints = jn->as_array();
    if (!joints || joints->empty() || joints->size() > static_cast<size_t>(kMaxJoints))
        r.fail(jn, "joint",
               fmt::format("must be 1 to {} [[joint]] tables, not {}", kMaxJoints,
                           joints ? joints->size() : 0));
    for (size_t i = 0; i < joints->size(); ++i)
        m.joints.push_back(read_joint(r, joints->get(i), fmt::format("joint[{}]", i + 1), bus));
    if (bus || root.get("gripper")) {
        m.gripper = read_gripper(r, r.need(root, "gripper", "gripper", nullptr), bus);
        m.has_gripper = true;
    } else {
        m.has_gripper = false;
    }
    return m;
}

// Shortest text that reads back to the same double, so print/parse is a round trip.
std::string num(double v) {
    std::string s = fmt::format("{}", v);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

void print_actuator(std::ostringstream& o, const Actuator& a, const std::string& table) {
    o << fmt::format("[{}]\n", table);
    if (!a.servo.empty()) o << fmt::format("servo = {}   # a model of the registry (data/servos)\n", toml_basic_string(a.servo));
    o << "devices = [";
    for (size_t i = 0; i < a.devices.size(); ++i)
        o << fmt::format("{}{{ id = {}, direction = {} }}", i ? ", " : " ", a.devices[i].id,
                         a.devices[i].direction);
    o << " ]\n";
    o << fmt::format("units_per_degree = {}        # raw = zero_units + direction * units_per_degree * deg\n",
                     num(a.units_per_degree));
    o << fmt::format("zero_units = {}\n", num(a.zero_units));
    o << fmt::format("raw_range = [{}, {}]\n", a.raw_min, a.raw_max);
    o << fmt::format("speed_units_per_deg_s = {}   # raw speed units per joint deg/s\n",
                     num(a.speed_units_per_deg_s));
    o << fmt::format("speed_raw_max = {}\n", a.speed_raw_max);
}

void print_drive(std::ostringstream& o, const DriveTrain& d, const std::string& table) {
    if (d.gear_ratio == 0) return;
    o << fmt::format("[{}]\n", table);
    o << fmt::format("motor = {}\nno_load_rpm = {}\nstall_torque_mnm = {}\n",
                     toml_basic_string(d.motor), num(d.no_load_rpm), num(d.stall_torque_mnm));
    o << fmt::format("gear_ratio = {}\nencoder = {}\nencoder_cpr = {}\n", num(d.gear_ratio),
                     toml_basic_string(d.encoder), d.encoder_cpr);
}

// One [[joint]] table: a revolute joint's limits in degrees, a prismatic one's in mm.
void print_joint(std::ostringstream& o, const Joint& j, size_t number, bool bus) {
    const bool mm = j.type == JointType::prismatic;
    auto out = [&](double v) { return num(mm ? v : rad_to_deg(v)); };
    o << fmt::format("\n[[joint]]   # joint {}\nname = {}\ntype = \"{}\"\n", number,
                     toml_basic_string(j.name), mm ? "prismatic" : "revolute");
    o << fmt::format("dh = {{ alpha_deg = {}, a_mm = {}, d_mm = {}, theta_offset_deg = {} }}\n",
                     num(rad_to_deg(j.dh.alpha)), num(j.dh.a), num(j.dh.d),
                     num(rad_to_deg(j.dh.theta_offset)));
    o << fmt::format("{} = [{}, {}]\n", mm ? "limits_mm" : "limits_deg", out(j.min), out(j.max));
    o << fmt::format("{} = {}\n{} = {}\n", mm ? "max_speed_mm_s" : "max_speed_deg_s", out(j.max_speed),
                     mm ? "max_accel_mm_s2" : "max_accel_deg_s2", out(j.max_accel));
    if (bus) print_actuator(o, j.actuator, "joint.actuator");
    print_drive(o, j.drive, "joint.drive");
}

// Line of the TOML node a field path names ("joint[2].dh.alpha_deg": joints count from 1 in
// messages, other lists from 0), or of the deepest node on the path that exists; 0 if none.
int line_of_field(const toml::table& root, const std::string& field) {
    const toml::node* node = &root;
    int line = 0;
    size_t pos = 0;
    while (pos < field.size() && node) {
        size_t dot = field.find('.', pos);
        std::string seg = field.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
        pos = dot == std::string::npos ? field.size() : dot + 1;
        std::optional<size_t> index;
        if (auto bracket = seg.find('['); bracket != std::string::npos) {
            index = std::stoul(seg.substr(bracket + 1));
            if (seg.compare(0, bracket, "joint") == 0 && *index > 0) --*index;
            seg = seg.substr(0, bracket);
        }
        const toml::table* t = node->as_table();
        node = t ? t->get(seg) : nullptr;
        if (node && index) {
            const toml::array* a = node->as_array();
            node = a ? a->get(*index) : nullptr;
        }
        if (node && node->source().begin.line > 0) line = static_cast<int>(node->source().begin.line);
    }
    return line;
}

// A named servo must be a registry model of the model's protocol (a DC controller is no servo).
template <class Bad>
void check_servo_name(Protocol protocol, const std::string& servo, const std::string& field, Bad&& bad) {
    if (servo.empty()) return;
    const registry::ServoModel* s = registry::find_servo(servo);
    if (!s) bad(field, fmt::format("{} is not a servo model of the registry (data/servos)", printable_quote(servo)));
    const int wanted = protocol == Protocol::dynamixel1 ? 1 : protocol == Protocol::dynamixel2 ? 2 : 0;
    if (s->protocol != wanted)
        bad(field, fmt::format("{} speaks Dynamixel Protocol {}.0, the model's protocol is {}",
                               s->name, s->protocol, to_string(protocol)));
}

// A DC joint's drive train: its full speed (no_load_rpm / gear_ratio) sets the meaning of the
// protocol's SPEED 127 and the simulated motor's speed, its encoder the counts per degree; a
// zero or a missing one would divide by zero later, so it is refused here.
template <class Bad>
void check_dc_drive(const DriveTrain& d, const std::string& path, Bad&& bad) {
    const std::pair<const char*, double> needed[] = {
        {"gear_ratio", d.gear_ratio}, {"no_load_rpm", d.no_load_rpm}, {"encoder_cpr", d.encoder_cpr}};
    for (const auto& [field, value] : needed)
        if (!(value > 0))
            bad(path + "." + field,
                fmt::format("a DC joint needs its drive train's {} (> 0)", field));
}

}  // namespace

const std::vector<std::string>& builtin_model_names() {
    static const std::vector<std::string> names = {"ai-arm", "dc-arm", "dc-arm-left",
                                                   "openmanipulator-x", "ur5"};
    return names;
}

std::optional<Model> builtin_model(std::string_view name) {
    if (name == "ai-arm") return make_ai_arm();
    if (name == "dc-arm") return make_dc_arm(false);
    if (name == "dc-arm-left") return make_dc_arm(true);
    if (name == "openmanipulator-x") return detail::make_openmanipulator_x();
    if (name == "ur5") return detail::make_ur5();
    return std::nullopt;
}

Model parse_model_toml(std::string_view text, const std::string& origin) {
    toml::table root;
    Model m;
    try {
        root = parse_toml_text(text, origin);
        m = read_model(TomlReader(origin), root);
    } catch (const TomlError& e) {
        throw ModelError(e.origin, e.line, e.field, e.what());
    }
    try {
        validate_model(m, origin);
    } catch (const ModelError& e) {
        // validate_model sees only the model; point the message at the field's line.
        int line = line_of_field(root, e.field());
        if (line == 0) throw;
        std::string what = e.what();
        std::string prefix = origin + ": ";
        if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
        throw ModelError(origin, line, e.field(), fmt::format("{}:{}: {}", origin, line, what));
    }
    return m;
}

Model load_model_file(const std::string& path) {
    std::string text;
    if (!read_text_file(path, text))
        throw ModelError(path, 0, "", fmt::format("{}: cannot open the model file", path));
    return parse_model_toml(text, path);
}

Model resolve_model(std::string_view name_or_path) {
    if (auto m = builtin_model(name_or_path)) return *m;
    std::string path(name_or_path);
    std::ifstream probe(path);
    if (!probe) {
        std::string names;
        for (auto& n : builtin_model_names()) names += (names.empty() ? "" : ", ") + n;
        throw ModelError(path, 0, "",
                         fmt::format("{} is neither a built-in model ({}) nor a readable model "
                                     "file",
                                     printable_quote(path), names));
    }
    return load_model_file(path);
}

namespace {

// The model's fields outside its joints' and gripper's: name, protocol, serial line, joint
// count, the DC protocol's joint structure, the tool offset.
template <class Bad>
void check_model_fields(const Model& m, Bad&& bad) {
    if (m.name.empty()) bad("name", "must not be empty");
    if (m.protocol == Protocol::dc && m.arm_id != 1 && m.arm_id != 2)
        bad("arm_id", "must be 1 (right) or 2 (left) for the dc protocol");
    if (m.serial.baud <= 0) bad("serial.baud", "must be positive");
    if (m.serial.return_delay_us < 0) bad("serial.return_delay_us", "must not be negative");
    if (m.joints.empty() || m.joints.size() > static_cast<size_t>(kMaxJoints))
        bad("joint", fmt::format("must be 1 to {} joints, not {}", kMaxJoints, m.joints.size()));
    if (m.protocol == Protocol::dc && !has_thesis_structure(m)) {
        // thesis_structure_problem is "FIELD: what"; the error names that field.
        const std::string why = thesis_structure_problem(m);
        const size_t colon = why.find(": ");
        bad(why.substr(0, colon), "the DC protocol's arm packets carry five joints of the thesis's "
                                  "structure: " + why.substr(colon + 2));
    }
    if (!m.base.xyz.allFinite() || !m.base.rpy.allFinite()) bad("base", "must be finite");
    if (!m.tool.xyz.allFinite() || !m.tool.rpy.allFinite()) bad("tool", "must be finite");
}

}  // namespace

void validate_model(const Model& m, const std::string& origin) {
    auto bad = [&](const std::string& field, const std::string& what) {
        throw ModelError(origin, 0, field, fmt::format("{}: {}: {}", origin, field, what));
    };
    check_model_fields(m, bad);
    const bool bus = m.protocol != Protocol::none;
    std::set<int> ids;
    auto check_actuator = [&](const Actuator& a, const std::string& path, double min, double max) {
        if (!bus) {
            if (!a.devices.empty() || !a.servo.empty())
                bad(path, "a kinematics-only model (protocol \"none\") has no actuators");
            return;
        }
        check_servo_name(m.protocol, a.servo, path + ".servo", bad);
        if (a.devices.empty()) bad(path + ".devices", "must name at least one device");
        int id_max = m.protocol == Protocol::dc ? 12 : 253;
        for (auto& d : a.devices) {
            if (d.id < (m.protocol == Protocol::dc ? 1 : 0) || d.id > id_max)
                bad(path + ".devices", fmt::format("id {} is outside {}..{}", d.id,
                                                   m.protocol == Protocol::dc ? 1 : 0, id_max));
            if (!ids.insert(d.id).second)
                bad(path + ".devices", fmt::format("id {} is used twice", d.id));
        }
        if (a.devices.size() == 2 && a.devices[0].direction == a.devices[1].direction)
            bad(path + ".devices", "a tandem pair is mounted mirrored: directions must differ");
        if (!(a.units_per_degree > 0)) bad(path + ".units_per_degree", "must be positive");
        if (a.raw_min >= a.raw_max) bad(path + ".raw_range", "min must be below max");
        if (!(a.speed_units_per_deg_s > 0)) bad(path + ".speed_units_per_deg_s", "must be positive");
        if (a.speed_raw_max <= 0) bad(path + ".speed_raw_max", "must be positive");
        for (auto& d : a.devices)
            for (double lim : {min, max}) {
                double raw = angle_to_raw(a, d, lim);
                if (raw < a.raw_min - 0.5 || raw > a.raw_max + 0.5)
                    bad(path, fmt::format("the limit {:.1f} deg maps to raw {:.1f}, outside the "
                                          "device's {}..{}",
                                          rad_to_deg(lim), raw, a.raw_min, a.raw_max));
            }
    };
    for (size_t i = 0; i < m.joints.size(); ++i) {
        const Joint& j = m.joints[i];
        std::string path = fmt::format("joint[{}]", i + 1);
        const bool mm = j.type == JointType::prismatic;
        if (j.name.empty()) bad(path + ".name", "must not be empty");
        const DhRow& dh = j.dh;
        if (!std::isfinite(dh.alpha) || !std::isfinite(dh.a) || !std::isfinite(dh.d) ||
            !std::isfinite(dh.theta_offset))
            bad(path + ".dh", "every DH parameter must be finite");
        const std::string limits = path + (mm ? ".limits_mm" : ".limits_deg");
        if (!(j.min < j.max)) bad(limits, "min must be below max");
        if (!mm && (j.min < -2 * kPi || j.max > 2 * kPi)) bad(limits, "must lie within -360..360 deg");
        if (!(j.max_speed > 0)) bad(path + (mm ? ".max_speed_mm_s" : ".max_speed_deg_s"), "must be positive");
        if (!(j.max_accel > 0)) bad(path + (mm ? ".max_accel_mm_s2" : ".max_accel_deg_s2"), "must be positive");
        // An actuator maps joint degrees to raw units (angle_to_raw): a slide has none.
        if (mm && bus)
            bad(path + ".type", "a prismatic joint needs a kinematics-only model (protocol \"none\"): "
                                "actuators map joint degrees");
        check_actuator(j.actuator, path + ".actuator", j.min, j.max);
        if (m.protocol == Protocol::dc && j.actuator.devices.size() != 1)
            bad(path + ".actuator.devices", "a DC joint has exactly one controller");
        if (m.protocol == Protocol::dc) check_dc_drive(j.drive, path + ".drive", bad);
    }
    if (!m.has_gripper) {
        if (bus) bad("gripper", "a model with a bus has a gripper");
        return;
    }
    if (!(m.gripper.min < m.gripper.max)) bad("gripper.limits_deg", "min must be below max");
    for (double v : {m.gripper.open, m.gripper.close})
        if (v < m.gripper.min || v > m.gripper.max)
            bad("gripper", "open_deg and close_deg must lie within limits_deg");
    if (!(m.gripper.max_speed > 0)) bad("gripper.max_speed_deg_s", "must be positive");
    check_actuator(m.gripper.actuator, "gripper.actuator", m.gripper.min, m.gripper.max);
    if (m.protocol == Protocol::dc) check_dc_drive(m.gripper.drive, "gripper.drive", bad);
}

namespace {

// The first way a model departs from the thesis's structure: the field (joint 0 for the whole
// model) and what it must be; no allocation, as the closed-form IK asks on every call.
struct StructureFault {
    int joint = 0;      // 1..5, or 0 for a field of the whole model
    const char* field;  // "dh.a_mm"
    const char* must;   // "must be 0"
};

std::optional<StructureFault> thesis_fault(const Model& m) {
    if (m.joints.size() != static_cast<size_t>(kThesisJointCount))
        return StructureFault{0, "joint", "must be five joints"};
    if (m.convention != DhConvention::standard)
        return StructureFault{0, "dh_convention", "must be standard"};
    if (m.base.xyz != Eigen::Vector3d::Zero() || m.base.rpy != Eigen::Vector3d::Zero())
        return StructureFault{0, "base", "must be no offset (the closed form's base frame is frame 0)"};
    if (m.tool.xyz != Eigen::Vector3d::Zero() || m.tool.rpy != Eigen::Vector3d::Zero())
        return StructureFault{0, "tool", "must be no offset (the closed form's tool frame is frame 5)"};
    for (int i = 0; i < kThesisJointCount; ++i) {
        const Joint& j = m.joints[static_cast<size_t>(i)];
        if (j.type != JointType::revolute) return StructureFault{i + 1, "type", "must be revolute"};
        if (!(std::abs(rad_to_deg(j.dh.alpha) - kAlphaDeg[static_cast<size_t>(i)]) <= 1e-9))
            return StructureFault{i + 1, "dh.alpha_deg", "must be -90, 90, -90, 90, 0 for joints 1 to 5"};
        if (j.dh.a != 0) return StructureFault{i + 1, "dh.a_mm", "must be 0"};
        if ((i == 0 || i == 1 || i == 3) && j.dh.d != 0)
            return StructureFault{i + 1, "dh.d_mm", "must be 0 for joints 1, 2 and 4 (a spherical shoulder)"};
        if ((i == 2 || i == 4) && !(j.dh.d > 0))
            return StructureFault{i + 1, "dh.d_mm", "must be positive (a link length)"};
    }
    return std::nullopt;
}

}  // namespace

std::string thesis_structure_problem(const Model& m) {
    const auto f = thesis_fault(m);
    if (!f) return {};
    if (f->joint == 0) return fmt::format("{}: {}", f->field, f->must);
    return fmt::format("joint[{}].{}: {}", f->joint, f->field, f->must);
}

bool has_thesis_structure(const Model& m) { return !thesis_fault(m).has_value(); }

std::string bus_motion_problem(const Model& m) {
    if (m.protocol == Protocol::none)
        return fmt::format("model {} is kinematics-only (protocol none): it has no bus", m.name);
    return {};
}

std::string model_to_toml(const Model& m) {
    std::ostringstream o;
    o << "# armkit arm model. Angles in degrees, lengths in mm; 1 to 8 joints, revolute or prismatic.\n"
         "# Kinematics: standard DH, T = Rot(z, q + theta_offset) Trans(z, d) Trans(x, a) Rot(x, alpha),\n"
         "# or modified (Craig) DH, T = Rot(x, alpha) Trans(x, a) Rot(z, q + theta_offset) Trans(z, d);\n"
         "# a prismatic joint adds q [mm] to d. Then the tool offset: Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll).\n"
         "# armkit's closed-form IK needs the thesis's joint structure: five revolute joints, standard DH,\n"
         "# alpha = -90, 90, -90, 90, 0, every a = 0, d1 = d2 = d4 = 0, no tool offset; d3 (upper arm)\n"
         "# and d5 (forearm) are yours to set. Any other model uses the numeric IK.\n";
    o << fmt::format("name = {}\n", toml_basic_string(m.name));
    o << fmt::format("description = {}\n", toml_basic_string(m.description));
    o << fmt::format("protocol = \"{}\"   # dynamixel1, dynamixel2, dc (DC joint controllers) or none (kinematics only)\n",
                     to_string(m.protocol));
    o << fmt::format("arm_id = {}          # dc protocol ARM field: 1 right, 2 left\n", m.arm_id);
    o << fmt::format("dh_convention = \"{}\"\n\n",
                     m.convention == DhConvention::modified ? "modified" : "standard");
    o << fmt::format("[serial]\nbaud = {}\nreturn_delay_us = {}\n", m.serial.baud,
                     num(m.serial.return_delay_us));
    // Only a model with a base offset (one read from a URDF) has [base]: the built-ins print as before.
    if (m.base.xyz != Eigen::Vector3d::Zero() || m.base.rpy != Eigen::Vector3d::Zero())
        o << fmt::format("\n[base]   # frame 0 in the world frame: Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)\n"
                         "xyz_mm = [{}, {}, {}]\nrpy_deg = [{}, {}, {}]\n",
                         num(m.base.xyz.x()), num(m.base.xyz.y()), num(m.base.xyz.z()),
                         num(rad_to_deg(m.base.rpy.x())), num(rad_to_deg(m.base.rpy.y())),
                         num(rad_to_deg(m.base.rpy.z())));
    o << fmt::format("\n[tool]   # the tool frame in the last joint's frame\nxyz_mm = [{}, {}, {}]\n"
                     "rpy_deg = [{}, {}, {}]\n",
                     num(m.tool.xyz.x()), num(m.tool.xyz.y()), num(m.tool.xyz.z()),
                     num(rad_to_deg(m.tool.rpy.x())), num(rad_to_deg(m.tool.rpy.y())),
                     num(rad_to_deg(m.tool.rpy.z())));
    for (size_t i = 0; i < m.joints.size(); ++i) print_joint(o, m.joints[i], i + 1, m.protocol != Protocol::none);
    if (!m.has_gripper) return o.str();
    o << fmt::format("\n[gripper]\nname = {}\nopen_deg = {}\nclose_deg = {}\nlimits_deg = [{}, {}]\n",
                     toml_basic_string(m.gripper.name), num(rad_to_deg(m.gripper.open)),
                     num(rad_to_deg(m.gripper.close)), num(rad_to_deg(m.gripper.min)),
                     num(rad_to_deg(m.gripper.max)));
    o << fmt::format("max_speed_deg_s = {}\n", num(rad_to_deg(m.gripper.max_speed)));
    if (m.protocol != Protocol::none) print_actuator(o, m.gripper.actuator, "gripper.actuator");
    print_drive(o, m.gripper.drive, "gripper.drive");
    return o.str();
}

double angle_to_raw(const Actuator& act, const BusDevice& dev, double angle_rad) {
    return act.zero_units + dev.direction * act.units_per_degree * rad_to_deg(angle_rad);
}

double raw_to_angle(const Actuator& act, const BusDevice& dev, double raw) {
    return deg_to_rad((raw - act.zero_units) / (dev.direction * act.units_per_degree));
}

std::optional<int> joint_of_device(const Model& model, int id) {
    for (size_t i = 0; i < model.joints.size(); ++i)
        for (auto& d : model.joints[i].actuator.devices)
            if (d.id == id) return static_cast<int>(i);
    for (auto& d : model.gripper.actuator.devices)
        if (d.id == id) return -1;
    return std::nullopt;
}

}  // namespace arm
