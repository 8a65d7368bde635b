// Numeric IK for a model without the thesis's closed form (numeric_ik.hpp on chain_of_model):
// the answer nearest the seed's descent, or with --all every distinct one the restarts find; a
// failure named: out of reach, only outside a joint's limits, or no convergence (the best error).

#include "arm/kinematics/numeric_ik_all.hpp"
#include "arm/kinematics/numeric_ik_limits.hpp"
#include "arm_ik.hpp"

namespace armik {

namespace {

void append_joints(fmt::memory_buffer& out, const arm::JointVector& q, const Context& c, bool json) {
    for (int i = 0; i < q.size(); ++i) {
        if (i) out.push_back(json ? ',' : ' ');
        armcli::append_number(out, armcli::joint_value_out(c.model, i, q[i], c.opt.format.rad), c.opt.format.precision);
    }
}

// The record's key in JSON: "pose" for a pose record, "target" for the others (as the closed
// form's); its rotation entries with six more decimals.
void append_record(const Context& c, const Target& t, fmt::memory_buffer& out) {
    const bool pose = t.given == arm::IkTask::pose;
    fmt::format_to(std::back_inserter(out), "{{\"{}\":[", pose ? "pose" : "target");
    append_values(out, *t.values, c.opt.format.precision + (pose ? 6 : 0));
    out.push_back(']');
}

void append_answer(const Context& c, const Target& t, const arm::JointVector& q, fmt::memory_buffer& out) {
    const arm::TaskError e = arm::task_error(c.chain, q, t.pose, t.task);
    const int prec = c.opt.format.precision;
    const char* angle_unit = c.opt.format.rad ? " rad" : " deg";
    auto it = std::back_inserter(out);
    if (c.opt.format.json) {
        append_record(c, t, out);
        fmt::format_to(it, ",\"q\":[");
        append_joints(out, q, c, true);
        fmt::format_to(it, "],\"position_error\":");
        armcli::append_number(out, e.position_mm, prec + 3);
        if (t.task != arm::IkTask::position) {
            fmt::format_to(it, ",\"{}\":", t.task == arm::IkTask::pose ? "orientation_error" : "approach_error");
            armcli::append_number(out, e.orientation_rad * c.angle_scale, prec + 3);
        }
        fmt::format_to(it, "}}\n");
        return;
    }
    append_joints(out, q, c, false);
    if (t.task == arm::IkTask::position_approach) {
        // A comment, so the line stays a joint record for the next tool in the pipe.
        fmt::format_to(it, "  # approach error ");
        armcli::append_number(out, e.orientation_rad * c.angle_scale, prec);
        fmt::format_to(it, "{}", angle_unit);
    }
    out.push_back('\n');
}

void append_all(const Context& c, const Target& t, const std::vector<arm::ChainVector>& sols, fmt::memory_buffer& out) {
    auto it = std::back_inserter(out);
    if (!c.opt.format.json) {
        for (const arm::ChainVector& q : sols) {
            append_joints(out, q, c, false);
            out.push_back('\n');
        }
        return;
    }
    append_record(c, t, out);
    fmt::format_to(it, ",\"solutions\":[");
    for (size_t k = 0; k < sols.size(); ++k) {
        if (k) out.push_back(',');
        fmt::format_to(it, "{{\"q\":[");
        append_joints(out, sols[k], c, true);
        // Numeric answers are always within the limits (the closed form's may not be).
        fmt::format_to(it, "],\"within_limits\":true}}");
    }
    fmt::format_to(it, "]}}\n");
}

std::string value_text(const arm::ChainJoint& j, double v) {
    return j.type == arm::JointType::prismatic ? fmt::format("{:.1f} mm", v) : fmt::format("{:.1f} deg", arm::rad_to_deg(v));
}

// The best error of a failed solve, and the budget spent: "the best of 21 descents (20
// restarts) is 3.2 mm and 4.1 deg away" (no angle for the position task).
std::string no_convergence_text(const Context& c, const Target& t, const arm::NumericIkResult& r) {
    const std::string budget = c.opt.restarts && !c.opt.timeout_ms
                                   ? fmt::format("{} restarts", r.restarts)
                                   : fmt::format("{} restarts in {} ms", r.restarts, c.numeric.timeout_ms);
    const std::string angle = t.task == arm::IkTask::position
                                  ? ""
                                  : fmt::format(" and {:.3f} deg", arm::rad_to_deg(r.orientation_error_rad));
    return fmt::format("no joint values within the limits found ({}): the best is {:.3f} mm{} away", budget,
                       r.position_error_mm, angle);
}

// Why no answer was found: what the solve said, or what a second solve without the limits
// shows. An answer within the limits after all (a joint a turn away) is written.
bool explain_failure(const Context& c, const Target& t, const arm::NumericIkResult& r, arm::JointVector& seed,
                     fmt::memory_buffer& out, std::string& error) {
    const std::string what = target_text(t);
    if (r.status == arm::NumericIkStatus::out_of_reach) {
        error = fmt::format("{} is out of reach: {}", what, r.message);
        return false;
    }
    arm::NumericIkOptions o = c.numeric;
    o.task = t.task;
    const arm::LimitVerdict v = arm::numeric_ik_limit_verdict(c.chain, t.pose, seed, o);
    if (v.kind == arm::LimitVerdict::Kind::inside) {
        seed = v.q;
        if (c.opt.all) append_all(c, t, {v.q}, out);
        else append_answer(c, t, v.q, out);
        return true;
    }
    if (v.kind == arm::LimitVerdict::Kind::outside) {
        const arm::ChainJoint& j = c.chain.joints[static_cast<size_t>(v.joint)];
        error = fmt::format("{} is reachable only outside the joint limits: joint {} ({}) would be {}, its limits are {} to {}",
                            what, v.joint + 1, j.name, value_text(j, v.value), value_text(j, j.min), value_text(j, j.max));
        return false;
    }
    error = fmt::format("{}: no convergence: {}", what, no_convergence_text(c, t, r));
    return false;
}

}  // namespace

bool answer_numeric(const Context& c, const Target& t, arm::JointVector& seed, fmt::memory_buffer& out,
                    std::string& error) {
    arm::NumericIkOptions o = c.numeric;
    o.task = t.task;
    if (c.opt.all) {
        const std::vector<arm::ChainVector> sols = arm::numeric_ik_all(c.chain, t.pose, seed, o);
        if (!sols.empty()) {
            append_all(c, t, sols, out);
            seed = sols.front();
            return true;
        }
    }
    const arm::NumericIkResult r = arm::numeric_ik(c.chain, t.pose, seed, o);
    if (r.status != arm::NumericIkStatus::ok) return explain_failure(c, t, r, seed, out, error);
    seed = r.q;
    if (c.opt.all) append_all(c, t, {r.q}, out);
    else append_answer(c, t, r.q, out);
    return true;
}

}  // namespace armik
