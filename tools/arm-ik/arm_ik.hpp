// arm-ik's parts (docs/kinematics.md "Which solver arm-ik uses"): the options, a record read
// into a target and the task asked of it (target.cpp), the closed form of the thesis arms
// (closed_form.cpp) and numeric IK for any other serial chain (numeric.cpp).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arm/kinematics/chain.hpp"
#include "arm/kinematics/ik.hpp"
#include "arm/kinematics/numeric_ik.hpp"
#include "cli.hpp"

namespace armik {

struct Options {
    armcli::ModelOptions model;
    armcli::FormatOptions format;
    std::vector<double> seed;
    bool all = false;
    std::optional<double> swivel, roll;
    std::string solver = "auto";  // auto | closed | numeric
    std::string task;             // empty (from the record), pose, approach or position
    std::optional<double> timeout_ms;
    std::optional<int> restarts;
    std::vector<std::string> record;
};

// Everything one record needs, set up once.
struct Context {
    const arm::Model& model;
    const Options& opt;
    bool closed_form = true;        // the thesis's closed form, else numeric_ik on `chain`
    arm::SerialChain chain;         // chain_of_model(model), for the numeric path
    arm::PositionIkOptions ik;      // the closed form's --swivel, --roll
    arm::NumericIkOptions numeric;  // --timeout-ms, --restarts (the task is per record)
    double angle_scale = 1;         // printed angle per radian: 180/π, or 1 with --rad
};

// A record read: its numbers, the task they carry and the task asked (--task may loosen it).
struct Target {
    std::vector<double>* values = nullptr;
    arm::IkTask given = arm::IkTask::position;  // 3 numbers: position, 6: approach, 12: pose
    arm::IkTask task = arm::IkTask::position;   // what is solved
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // position; rotation or approach as z
};

// The conditions a task sets: 6 (pose), 5 (position and approach axis), 3 (position).
int conditions(arm::IkTask task);
// "pose", "approach", "position": --task's names.
std::string_view task_name(arm::IkTask task);
std::optional<arm::IkTask> task_of_name(std::string_view name);

// Reads a record into `t` (t.values must point at a buffer); false with `error` set for a bad
// record or a task it cannot be asked.
bool read_target(const Context& c, std::string_view record, Target& t, std::string& error);

// "(x, y, z)" or "pose at (x, y, z)": how messages name a target.
std::string target_text(const Target& t);

bool answer_closed(const Context& c, const Target& t, arm::JointVector& seed, fmt::memory_buffer& out,
                   std::string& error);
bool answer_numeric(const Context& c, const Target& t, arm::JointVector& seed, fmt::memory_buffer& out,
                    std::string& error);

void append_values(fmt::memory_buffer& out, const std::vector<double>& v, int precision);

}  // namespace armik
