// The closed form of the thesis arms (ik.hpp): pose records through ik_pose (ik_pose_all with
// --all), approach and position records through the elbow's swivel family.

#include "arm/kinematics/ik.hpp"
#include "arm_ik.hpp"

namespace armik {

namespace {

void append_joints(fmt::memory_buffer& out, const arm::JointVector& q, const Context& c, bool json) {
    for (int i = 0; i < arm::kThesisJointCount; ++i) {
        if (i) out.push_back(json ? ',' : ' ');
        armcli::append_number(out, q[i] * c.angle_scale, c.opt.format.precision);
    }
}

void append_all(const Context& c, const Target& t, const arm::JointVector& seed, fmt::memory_buffer& out) {
    const bool json = c.opt.format.json;
    auto it = std::back_inserter(out);
    std::array<arm::JointVector, 4> sols;
    const int n = arm::ik_pose_all(c.model, t.pose, seed, sols);
    if (json) {
        fmt::format_to(it, "{{\"pose\":[");
        append_values(out, *t.values, c.opt.format.precision + 6);
        fmt::format_to(it, "],\"solutions\":[");
    }
    for (int k = 0; k < n; ++k) {
        const auto outside = arm::first_joint_outside_limits(c.model, sols[k]);
        if (json) {
            if (k) out.push_back(',');
            fmt::format_to(it, "{{\"q\":[");
            append_joints(out, sols[k], c, true);
            fmt::format_to(it, "],\"within_limits\":{}}}", outside ? "false" : "true");
        } else {
            append_joints(out, sols[k], c, false);
            if (outside)
                fmt::format_to(it, "  # outside the limits of joint {} ({})", *outside + 1,
                               c.model.joints[*outside].name);
            out.push_back('\n');
        }
    }
    if (json) fmt::format_to(it, "]}}\n");
}

bool answer_pose(const Context& c, const Target& t, arm::JointVector& seed, fmt::memory_buffer& out,
                 std::string& error) {
    const arm::IkResult best = arm::ik_pose(c.model, t.pose, seed);
    if (best.status == arm::IkStatus::out_of_reach) {
        error = best.message;
        return false;
    }
    if (c.opt.all) {
        append_all(c, t, seed, out);
        if (best.status == arm::IkStatus::ok) seed = best.q;
        return true;
    }
    if (best.status != arm::IkStatus::ok) {
        error = best.message;
        return false;
    }
    seed = best.q;
    if (c.opt.format.json) {
        auto it = std::back_inserter(out);
        fmt::format_to(it, "{{\"pose\":[");
        append_values(out, *t.values, c.opt.format.precision + 6);
        fmt::format_to(it, "],\"q\":[");
        append_joints(out, best.q, c, true);
        fmt::format_to(it, "],\"singular\":{}}}\n", best.singular ? "true" : "false");
    } else {
        append_joints(out, best.q, c, false);
        out.push_back('\n');
    }
    return true;
}

}  // namespace

bool answer_closed(const Context& c, const Target& t, arm::JointVector& seed, fmt::memory_buffer& out,
                   std::string& error) {
    if (t.task == arm::IkTask::pose) return answer_pose(c, t, seed, out, error);
    const std::vector<double>& v = *t.values;
    const Eigen::Vector3d p = t.pose.translation();
    const bool approach = t.task == arm::IkTask::position_approach;
    // An approach record's direction as given (any length); a pose record's z axis.
    const Eigen::Vector3d a = v.size() == 6 ? Eigen::Vector3d(v[3], v[4], v[5]) : Eigen::Vector3d(t.pose.linear().col(2));
    const arm::IkResult r = approach ? arm::ik_approach(c.model, p, a, seed, c.ik) : arm::ik_position(c.model, p, seed, c.ik);
    if (r.status != arm::IkStatus::ok) {
        error = r.message;
        return false;
    }
    seed = r.q;
    const int prec = c.opt.format.precision;
    auto it = std::back_inserter(out);
    if (c.opt.format.json) {
        fmt::format_to(it, "{{\"target\":[");
        append_values(out, v, prec);
        fmt::format_to(it, "],\"q\":[");
        append_joints(out, r.q, c, true);
        fmt::format_to(it, "],\"swivel\":");
        armcli::append_number(out, r.swivel * c.angle_scale, prec);
        if (approach) {
            fmt::format_to(it, ",\"approach_error\":");
            armcli::append_number(out, r.approach_error * c.angle_scale, prec);
        }
        fmt::format_to(it, ",\"singular\":{}}}\n", r.singular ? "true" : "false");
    } else {
        append_joints(out, r.q, c, false);
        if (approach) {
            // A comment, so the line stays a joint record for the next tool in the pipe.
            fmt::format_to(it, "  # approach error ");
            armcli::append_number(out, r.approach_error * c.angle_scale, prec);
            fmt::format_to(it, "{}", c.opt.format.rad ? " rad" : " deg");
        }
        out.push_back('\n');
    }
    return true;
}

}  // namespace armik
