#include "plan_text.hpp"

#include <cmath>

#include "cli.hpp"

namespace grasp_tool {

namespace {

void append_angle(fmt::memory_buffer& out, double rad, const TextOptions& opt) {
    armcli::append_number(out, opt.rad ? rad : arm::rad_to_deg(rad), opt.precision);
}

void append_tail(fmt::memory_buffer& out, const ArmPlan& a, const TextOptions& opt, bool motion) {
    if (motion && opt.speed_deg_s) {
        fmt::format_to(std::back_inserter(out), " speed=");
        armcli::append_number(out, opt.rad ? arm::deg_to_rad(*opt.speed_deg_s) : *opt.speed_deg_s,
                              opt.precision);
    }
    if (!a.tag.empty()) fmt::format_to(std::back_inserter(out), " arm={}", a.tag);
    out.push_back('\n');
}

// Rounded to what is printed, so that -1e-17 prints as 0.00 and not -0.00.
double tidy(double v, int decimals) {
    const double k = std::pow(10.0, decimals);
    return std::round(v * k) / k + 0.0;
}

std::string vec(const Eigen::Vector3d& v, int decimals = 1) {
    return fmt::format("({:.{}f}, {:.{}f}, {:.{}f})", tidy(v.x(), decimals), decimals, tidy(v.y(), decimals),
                       decimals, tidy(v.z(), decimals), decimals);
}

}  // namespace

void append_step_records(fmt::memory_buffer& out, const ArmPlan& a, size_t i, const TextOptions& opt) {
    const arm::PlanStep& s = a.plan.steps[i];
    auto it = std::back_inserter(out);
    switch (s.kind) {
        case arm::StepKind::gripper_open:
            fmt::format_to(it, "gripper open");
            append_tail(out, a, opt, false);
            return;
        case arm::StepKind::gripper_close:
            fmt::format_to(it, "gripper close");
            append_tail(out, a, opt, false);
            return;
        case arm::StepKind::transit:
        case arm::StepKind::return_transit:
            if (s.joint >= 0) {
                fmt::format_to(it, "joint {} ", s.joint + 1);
                append_angle(out, s.q[s.joint], opt);
                append_tail(out, a, opt, true);
                return;
            }
            [[fallthrough]];
        default:
            fmt::format_to(it, "move");
            for (int j = 0; j < arm::kThesisJointCount; ++j) {
                out.push_back(' ');
                append_angle(out, s.q[j], opt);
            }
            append_tail(out, a, opt, true);
    }
}

std::string explain(const ArmPlan& a, const std::string& kind, const arm::GraspOptions& opt) {
    const arm::GraspPlan& p = a.plan;
    fmt::memory_buffer o;
    auto it = std::back_inserter(o);
    fmt::format_to(it, "arm-grasp: {} with {}{}\n", kind, a.model->name,
                   a.tag.empty() ? "" : fmt::format(" (arm={})", a.tag));
    fmt::format_to(it, "  calibration: {}{}\n", a.calibration->name,
                   a.calibration->note.find("ASSUMED") != std::string::npos
                       ? " (an ASSUMED default, not measured: calibrate with arm-calib)"
                       : "");
    fmt::format_to(it, "  target: camera {} mm -> base {} mm, {:.1f} mm from the shoulder\n",
                   vec(a.camera_target, 2), vec(p.target, 2), p.target.norm());
    const char* pref = opt.approach == arm::ApproachPreference::horizontal ? "horizontal"
                       : opt.approach == arm::ApproachPreference::above    ? "from above"
                                                                           : "any (position only)";
    fmt::format_to(it, "  approach: {} wanted; reached {} ({:.1f} deg off); grasp configuration {} of {}\n",
                   pref, vec(p.approach, 3), arm::rad_to_deg(p.approach_error), p.candidate + 1,
                   p.candidates);
    if (p.together)
        fmt::format_to(it, "  transit: all joints together\n");
    else
        fmt::format_to(it, "  transit: one joint at a time, order {}{}\n", arm::joint_order_text(p.order),
                       p.preferred_order ? " (as asked)" : " (another order: the one asked for collides)");
    if (!p.first_problem.empty()) fmt::format_to(it, "  not used: {}\n", p.first_problem);
    fmt::format_to(it, "  pre-grasp {:.0f} mm back along the approach, lift {:.0f} mm; clearance wanted {:.1f} mm, smallest {:.1f} mm\n",
                   opt.pre_grasp_mm, opt.lift_mm, opt.clearance_mm, p.min_clearance);
    fmt::format_to(it, "  {:>2}  {:<14} {:>8} {:>8} {:>8} {:>8} {:>8}  {:>8} {:>8} {:>8}  {:>9}  {}\n", "#",
                   "step", "q1", "q2", "q3", "q4", "q5", "x", "y", "z", "clearance", "nearest");
    for (size_t i = 0; i < p.steps.size(); ++i) {
        const arm::PlanStep& s = p.steps[i];
        fmt::format_to(it, "  {:>2}  {:<14}", i + 1, arm::step_label(s));
        for (int j = 0; j < arm::kThesisJointCount; ++j) fmt::format_to(it, " {:8.2f}", tidy(arm::rad_to_deg(s.q[j]), 2));
        fmt::format_to(it, "  {:8.1f} {:8.1f} {:8.1f}", tidy(s.position.x(), 1), tidy(s.position.y(), 1),
                       tidy(s.position.z(), 1));
        if (std::isfinite(s.clearance))
            fmt::format_to(it, "  {:7.1f}mm  {}\n", s.clearance, s.closest);
        else
            fmt::format_to(it, "  {:>9}\n", "-");
    }
    fmt::format_to(it, "  (angles in degrees, positions in base mm; clearance: the smallest along the step)\n");
    return fmt::to_string(o);
}

}  // namespace grasp_tool
