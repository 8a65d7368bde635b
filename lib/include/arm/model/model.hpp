// Part `model`: an arm as data, and the files that describe one.
//
// What it is: the model (this header: DH rows, joints and limits, actuators, gripper, serial
// defaults; built-in models and model files), the limit test (limits.hpp), the platform's
// obstacles (obstacles.hpp), the camera-to-arm calibration file (calibration.hpp) and the one
// TOML string writer both files use (toml_file.hpp; their reader is private, toml_reader.hpp).
//
// What it may include: base, registry (a joint's servo model), Eigen, and files (model and
// calibration files); no port header.
//
// An arm model: plain data describing one serial arm of 1 to 8 joints (revolute or prismatic,
// standard or modified DH, a tool offset), passed to free functions (kinematics, IK, protocol
// encoders, simulators). Some of those are derived for the thesis's five-joint structure only
// (the closed-form IK, the grasp planner, the DC protocol's packets); they check
// has_thesis_structure(). Internally every angle is in radians and every length in mm; the TOML
// model files use degrees for readability.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace arm {

inline constexpr int kMaxJoints = 8;         //!< a model has 1 to 8 joints
inline constexpr int kThesisJointCount = 5;  //!< the thesis arms' joints (has_thesis_structure)
//! Joint values q1..qn [rad, or mm for a prismatic joint], n = the model's joint count; at most
//! kMaxJoints, so no heap allocation. Size it: JointVector::Zero(n).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;

enum class JointType : uint8_t { revolute, prismatic };
//! Standard DH: T = Rot(z, θ) Trans(z, d) Trans(x, a) Rot(x, α); modified (Craig 1989):
//! T = Rot(x, α) Trans(x, a) Rot(z, θ) Trans(z, d).
enum class DhConvention : uint8_t { standard, modified };

enum class Protocol {
    dynamixel1,  //!< Dynamixel Protocol 1.0 (RX-64 servos, AI-Robot Arm)
    dynamixel2,  //!< Dynamixel Protocol 2.0 (X series, MX with the 2.0 firmware; arm/protocol/dxl2.hpp)
    dc,          //!< the project's DC joint-controller protocol (DC-Robot Arm, docs/dc-protocol.md)
    none,        //!< no bus: a kinematics-only model (no actuators; tools that talk to a bus refuse it)
};

std::string_view to_string(Protocol p);

//! One row of the DH table (standard: T = Rot(z,θ+θ_offset)·Trans(z,d)·Trans(x,a)·Rot(x,α); for
//! a prismatic joint q adds to d instead of θ).
struct DhRow {
    double alpha = 0;         //!< twist α [rad]
    double a = 0;             //!< link length a [mm]
    double d = 0;             //!< link offset d [mm]
    double theta_offset = 0;  //!< joint-angle offset added to q [rad]
};

//! One servo or joint controller on the bus and the sense it turns for a positive joint angle.
struct BusDevice {
    int id = 0;
    int direction = +1;  //!< +1: raw units grow with the joint angle; -1: mounted mirrored
};

//! How joint angles map to the bus: raw = zero_units + direction * units_per_degree * angle_deg.
struct Actuator {
    //! The servo model of the registry (data/servos, "XM430-W350"), or empty when not named.
    std::string servo;
    //! One device, or two for a joint driven by two servos in tandem (opposite directions).
    std::vector<BusDevice> devices;
    double units_per_degree = 1;  //!< raw position units per joint degree
    double zero_units = 0;        //!< raw position at joint angle 0
    int raw_min = 0;              //!< smallest raw position the device accepts
    int raw_max = 0;              //!< largest raw position the device accepts
    //! Raw speed units per joint deg/s (RX-64: 1 / (0.111 rpm · 6 deg/s per rpm); DC: 127 / full
    //! speed of the joint).
    double speed_units_per_deg_s = 1;
    int speed_raw_max = 0;  //!< largest raw speed value (RX-64: 1023, DC: 127)
};

//! Drive train of a DC joint (Table 2.3); unused for RX-64 joints (gear_ratio 0).
struct DriveTrain {
    std::string motor;             //!< Faulhaber motor type, e.g. "3863H024C"
    double no_load_rpm = 0;        //!< motor no-load speed [rpm]
    double stall_torque_mnm = 0;   //!< motor torque from Table 2.3 [mNm]
    double gear_ratio = 0;         //!< gearhead reduction (motor turns per joint turn)
    std::string encoder;           //!< encoder type, e.g. "HEDS-5500"
    int encoder_cpr = 0;           //!< encoder cycles (lines) per motor revolution
};

struct Joint {
    std::string name;     //!< e.g. "shoulder-pitch"
    JointType type = JointType::revolute;
    DhRow dh;
    double min = 0;       //!< lower joint limit [rad, or mm for a prismatic joint]
    double max = 0;       //!< upper joint limit [rad or mm]
    double max_speed = 0; //!< joint speed limit [rad/s or mm/s] (trajectories, speed= checks)
    double max_accel = 0; //!< joint acceleration limit [rad/s² or mm/s²] (trajectories)
    Actuator actuator;
    DriveTrain drive;
};

struct Gripper {
    std::string name = "gripper";
    double open = 0;   //!< gripper actuator angle when open [rad]
    double close = 0;  //!< gripper actuator angle when closed [rad]
    double min = 0;    //!< [rad]
    double max = 0;    //!< [rad]
    double max_speed = 0;  //!< [rad/s]
    Actuator actuator;
    DriveTrain drive;
};

struct SerialDefaults {
    int baud = 1000000;          //!< [bit/s]
    double return_delay_us = 0;  //!< device's reply delay [µs]
};

//! A fixed frame in the frame before it: a translation, then roll-pitch-yaw (fixed axes x, y, z:
//! R = Rz(yaw) Ry(pitch) Rx(roll)).
struct FrameOffset {
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  //!< [mm]
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  //!< roll, pitch, yaw [rad]
};
//! The tool frame in the last DH frame.
using ToolOffset = FrameOffset;

struct Model {
    std::string name;
    std::string description;
    Protocol protocol = Protocol::dynamixel1;
    int arm_id = 0;  //!< DC protocol ARM field: 1 right, 2 left; 0 for Dynamixel arms
    DhConvention convention = DhConvention::standard;
    std::vector<Joint> joints;  //!< 1 to kMaxJoints, base to tool
    //! Frame 0 (the first DH frame) in the world frame: zero for the built-ins; a URDF's chain
    //! (arm-fk --model robot.urdf) starts at its base link, rarely at a DH frame.
    FrameOffset base;
    ToolOffset tool;
    //! False only for a kinematics-only model (Protocol::none) whose file has no [gripper].
    bool has_gripper = true;
    Gripper gripper;
    SerialDefaults serial;
};

//! A model that failed to load or validate; says where (file, line) and which field.
class ModelError : public std::runtime_error {
public:
    ModelError(std::string file, int line, std::string field, const std::string& what);
    const std::string& file() const { return file_; }
    int line() const { return line_; }  //!< 0 when no line applies
    const std::string& field() const { return field_; }

private:
    std::string file_;
    int line_;
    std::string field_;
};

//! Names of the built-in models, in a stable order: the thesis arms ai-arm, dc-arm, dc-arm-left,
//! then openmanipulator-x (ROBOTIS, Protocol 2.0) and ur5 (kinematics only).
const std::vector<std::string>& builtin_model_names();

//! A built-in model by name, or nullopt.
std::optional<Model> builtin_model(std::string_view name);

//! Parse a TOML model file. Throws ModelError naming the file, line and field.
Model load_model_file(const std::string& path);

//! Parse TOML model text (`origin` names it in errors). Throws ModelError.
Model parse_model_toml(std::string_view text, const std::string& origin);

//! A built-in name or a path to a TOML file. Throws ModelError when neither.
Model resolve_model(std::string_view name_or_path);

//! The model as a commented TOML file that parse_model_toml reads back to an equal model.
std::string model_to_toml(const Model& model);

//! Checks ranges and structure (limits ordered, devices present, ids in range...). Throws
//! ModelError with the field named; `origin` names the model in the message.
void validate_model(const Model& model, const std::string& origin);

//! Raw device position for a joint angle [rad] of an actuator and one of its devices.
double angle_to_raw(const Actuator& act, const BusDevice& dev, double angle_rad);
//! Joint angle [rad] for a raw position of one device of the actuator.
double raw_to_angle(const Actuator& act, const BusDevice& dev, double raw);

//! Index (0..n-1) of the joint driven by bus device `id`, -1 for the gripper, nullopt if none.
std::optional<int> joint_of_device(const Model& model, int id);

//! The model's joint count n (1..kMaxJoints once validated).
inline int joint_count(const Model& model) { return static_cast<int>(model.joints.size()); }

//! True when the model has the thesis's joint structure, which the closed-form FK and IK, the
//! grasp planner and the DC protocol's arm packets are derived for: five revolute joints in
//! standard DH with α = -90, 90, -90, 90, 0 deg, every a = 0, d1 = d2 = d4 = 0, d3 > 0, d5 > 0
//! (a spherical shoulder, an elbow, a forearm roll and a wrist; Table 3.1), no base or tool offset.
bool has_thesis_structure(const Model& model);
//! Why the bus code cannot drive the model (motion records, packet targets, the request guard,
//! settling), or an empty string: it drives any serial chain of 1..kMaxJoints joints and a
//! gripper on a bus; a kinematics-only model (protocol none) has no bus.
std::string bus_motion_problem(const Model& model);
//! The joints the bus code drives of the model: all n of them.
inline int bus_joint_count(const Model& model) { return joint_count(model); }
//! Where the gripper sits beside joints 0..n-1 in what indexes both (packet targets, the request
//! guard, settling): past every joint a model can have, so that it never meets a joint's index.
inline constexpr int kGripperIndex = kMaxJoints;

//! Why the model does not have the thesis's structure ("joint[3].dh.a_mm: must be 0 ..."), naming
//! the field, or an empty string when it has it.
std::string thesis_structure_problem(const Model& model);

}  // namespace arm
