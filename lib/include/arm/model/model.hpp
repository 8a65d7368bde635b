// Part `model`: an arm as data, and the files that describe one.
//
// What it is: the model (this header: DH rows, joints and limits, actuators, gripper, serial
// defaults; built-in models and model files), the limit test (limits.hpp), the platform's
// obstacles (obstacles.hpp), the camera-to-arm calibration file (calibration.hpp) and the one
// TOML string writer both files use (toml_file.hpp; their reader is private, toml_reader.hpp).
//
// What it may include: base, Eigen, and files (model and calibration files); no port header.
//
// An arm model: plain data describing one 5-DOF arm of the thesis's joint structure, passed to
// free functions (kinematics, IK, protocol encoders, simulators). Internally every angle is in
// radians and every length in mm; the TOML model files use degrees for readability.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace arm {

inline constexpr int kJointCount = 5;
using JointVector = Eigen::Matrix<double, kJointCount, 1>;  //!< joint angles q1..q5 [rad]

enum class Protocol {
    dynamixel1,  //!< Dynamixel Protocol 1.0 (RX-64 servos, AI-Robot Arm)
    dynamixel2,  //!< Dynamixel Protocol 2.0 (X series, MX with the 2.0 firmware; arm/protocol/dxl2.hpp)
    dc,          //!< the project's DC joint-controller protocol (DC-Robot Arm, docs/dc-protocol.md)
};

std::string_view to_string(Protocol p);

//! One row of the standard DH table: T = Rot(z,θ+θ_offset)·Trans(z,d)·Trans(x,a)·Rot(x,α).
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
    DhRow dh;
    double min = 0;       //!< lower joint limit [rad]
    double max = 0;       //!< upper joint limit [rad]
    double max_speed = 0; //!< joint speed limit [rad/s] (trajectories, speed= checks)
    double max_accel = 0; //!< joint acceleration limit [rad/s²] (trajectories)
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

struct Model {
    std::string name;
    std::string description;
    Protocol protocol = Protocol::dynamixel1;
    int arm_id = 0;  //!< DC protocol ARM field: 1 right, 2 left; 0 for Dynamixel arms
    std::array<Joint, kJointCount> joints;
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

//! Names of the built-in models, in a stable order: ai-arm, dc-arm, dc-arm-left.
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

//! Index (0..4) of the joint driven by bus device `id`, -1 for the gripper, nullopt if none.
std::optional<int> joint_of_device(const Model& model, int id);

}  // namespace arm
