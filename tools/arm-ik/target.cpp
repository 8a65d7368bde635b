// A record read into a target, and the task asked of it.

#include <cmath>

#include "arm/records/record_ranges.hpp"
#include "arm_ik.hpp"
#include "records.hpp"

namespace armik {

namespace {

// A pose record's rotation must be one (to 1e-6: printed records are rounded).
std::optional<std::string> check_rotation(const Eigen::Matrix3d& R) {
    const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (off > 1e-6 || R.determinant() < 0)
        return fmt::format("the 3x3 part is not a rotation (RᵀR differs from I by {:.2g}, det {:.3f}; "
                           "expected r11 r12 r13 x r21 r22 r23 y r31 r32 r33 z)",
                           off, R.determinant());
    return std::nullopt;
}

std::string_view task_what(arm::IkTask task) {
    switch (task) {
        case arm::IkTask::pose: return "position and orientation";
        case arm::IkTask::position_approach: return "position and approach axis";
        case arm::IkTask::position: return "position";
    }
    return "?";
}

// The numbers into the target's pose: a pose record's rotation, an approach record's direction
// as the z axis (the rotation about it is left free by the approach task).
bool fill_pose(const std::vector<double>& v, Target& t, std::string& error) {
    if (v.size() == 12) {
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) t.pose.linear()(r, k) = v[static_cast<size_t>(4 * r + k)];
            t.pose.translation()[r] = v[static_cast<size_t>(4 * r + 3)];
        }
        if (auto e = check_rotation(t.pose.linear())) {
            error = *e;
            return false;
        }
        t.given = arm::IkTask::pose;
        return true;
    }
    t.pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    t.given = arm::IkTask::position;
    if (v.size() == 3) return true;
    const Eigen::Vector3d a(v[3], v[4], v[5]);
    if (!(a.norm() > 0)) {
        error = "the approach direction (ax ay az) is zero (expected a direction, any length)";
        return false;
    }
    t.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), a).toRotationMatrix();
    t.given = arm::IkTask::position_approach;
    return true;
}

// The task asked: --task, no stricter than the record; else the record's, which a numeric model
// must have the joints for (a pose asks six conditions, which four joints cannot meet).
bool choose_task(const Context& c, Target& t, std::string& error) {
    const int numbers = static_cast<int>(t.values->size());
    if (!c.opt.task.empty()) {
        const arm::IkTask asked = *task_of_name(c.opt.task);
        if (conditions(asked) > conditions(t.given)) {
            error = fmt::format("--task {} asks for the {}, which a record of {} numbers does not carry "
                                "(expected {})",
                                c.opt.task, task_what(asked), numbers,
                                asked == arm::IkTask::pose ? "a 12-number pose record"
                                                           : "x y z ax ay az or a 12-number pose record");
            return false;
        }
        t.task = asked;
        return true;
    }
    t.task = t.given;
    const int joints = arm::joint_count(c.model);
    if (!c.closed_form && conditions(t.task) > joints) {
        error = fmt::format("a record of {} numbers asks for the {} ({} conditions), which the {} joints of "
                            "model {} cannot meet in general: give --task {} to solve for less",
                            numbers, task_what(t.task), conditions(t.task), joints, c.model.name,
                            t.task == arm::IkTask::pose ? "approach or --task position" : "position");
        return false;
    }
    return true;
}

}  // namespace

int conditions(arm::IkTask task) {
    switch (task) {
        case arm::IkTask::pose: return 6;
        case arm::IkTask::position_approach: return 5;
        case arm::IkTask::position: return 3;
    }
    return 0;
}

std::string_view task_name(arm::IkTask task) {
    switch (task) {
        case arm::IkTask::pose: return "pose";
        case arm::IkTask::position_approach: return "approach";
        case arm::IkTask::position: return "position";
    }
    return "?";
}

std::optional<arm::IkTask> task_of_name(std::string_view name) {
    for (arm::IkTask t : {arm::IkTask::pose, arm::IkTask::position_approach, arm::IkTask::position})
        if (task_name(t) == name) return t;
    return std::nullopt;
}

bool read_target(const Context& c, std::string_view record, Target& t, std::string& error) {
    std::vector<double>& v = *t.values;
    if (auto e = armcli::parse_numbers(record, v)) {
        error = *e + " (expected x y z, x y z ax ay az, or a 12-number pose record)";
        return false;
    }
    if (v.size() != 3 && v.size() != 6 && v.size() != 12) {
        error = fmt::format("expected 3 numbers (x y z), 6 (x y z ax ay az) or 12 (a pose record), "
                            "got {}",
                            v.size());
        return false;
    }
    // Positions in mm, direction and rotation components alike: one bound keeps their squares
    // and products finite.
    if (auto e = arm::records::values_outside(v, arm::records::kLengthMm)) {
        error = *e;
        return false;
    }
    t.pose = Eigen::Isometry3d::Identity();
    return fill_pose(v, t, error) && choose_task(c, t, error);
}

std::string target_text(const Target& t) {
    const Eigen::Vector3d p = t.pose.translation();
    return fmt::format("{}({}, {}, {})", t.given == arm::IkTask::pose ? "pose at " : "", p.x(), p.y(), p.z());
}

void append_values(fmt::memory_buffer& out, const std::vector<double>& v, int precision) {
    for (size_t i = 0; i < v.size(); ++i) {
        if (i) out.push_back(',');
        armcli::append_number(out, v[i], precision);
    }
}

}  // namespace armik
