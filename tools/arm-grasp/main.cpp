// arm-grasp: a target seen by the cameras (bottle, tray or point, camera mm) in, a checked
// grasp plan out as motion-command records for arm-packet-encode.
#include <unistd.h>

#include "arm/model/calibration.hpp"
#include "arm/planning/grasp.hpp"
#include "calibration_cli.hpp"
#include "cli.hpp"
#include "plan_text.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

struct Options {
    armcli::ModelOptions model;
    std::string calib, left_model = "dc-arm-left", left_calib;
    std::string approach, order;
    bool together = false, no_alternatives = false, return_home = false, explain = false;
    bool base = false, rad = false, print_calibration = false;
    int precision = 3;
    double pre_grasp = 80, lift = 50, clearance = 20, check_step = 5;
    std::optional<double> speed;
    std::vector<std::string> record;
};

// The ranges of the options (docs/cli.md "Numbers").
constexpr arm::NumberRange kApproachMm{0, 400, "mm"};   // --pre-grasp, --lift
constexpr arm::NumberRange kClearanceMm{0, 500, "mm"};
constexpr arm::NumberRange kCheckStepMm{0.1, 100, "mm"};
constexpr arm::NumberRange kSpeedDegS = arm::above(0, arm::records::kSpeedDegS.hi, "deg/s");

struct Target {
    std::string kind;  // bottle, tray, point
    std::vector<Eigen::Vector3d> points;  // tray: left, right
    long line = 1;
};

std::optional<std::string> parse_target(std::string_view record, Target& t) {
    std::vector<std::string_view> tok;
    armcli::split_tokens(record, tok);
    const char* expected = "expected 'bottle X Y Z', 'tray XL YL ZL XR YR ZR' or 'point X Y Z'";
    if (tok.empty()) return std::string(expected);
    t.kind = std::string(tok[0]);
    size_t want = t.kind == "tray" ? 6 : (t.kind == "bottle" || t.kind == "point") ? 3 : 0;
    if (want == 0) return fmt::format("{} is not a target ({})", arm::printable_quote(tok[0]), expected);
    if (tok.size() - 1 != want)
        return fmt::format("{} needs {} numbers, got {} ({})", t.kind, want, tok.size() - 1, expected);
    std::vector<double> v;
    for (size_t i = 1; i < tok.size(); ++i) {
        double x;
        if (!armcli::parse_number(tok[i], x))
            return fmt::format("{} is not a number ({})", arm::printable_quote(tok[i]), expected);
        v.push_back(x);
    }
    if (auto e = arm::records::values_outside(v, arm::records::kLengthMm))
        return fmt::format("{} ({})", *e, expected);
    t.points.clear();
    for (size_t i = 0; i < v.size(); i += 3) t.points.emplace_back(v[i], v[i + 1], v[i + 2]);
    return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Plans a grasp of a target seen by the stereo cameras and writes it as motion-command "
        "records: home, gripper open, a transit one joint at a time (default order θ4 θ2 θ1 θ3 "
        "θ5) to the pre-grasp, grasp, gripper close, lift. Every configuration on the way is "
        "checked against the platform's obstacles and the joint limits; other IK branches and "
        "orders are tried when one collides. Targets (camera mm, unless --base): 'bottle X Y Z', "
        "'tray XL YL ZL XR YR ZR' (both arms, records tagged arm=right / arm=left), 'point X Y "
        "Z'; as arguments or one a line on standard input.",
        "arm-grasp"};
    armcli::configure_app(app, "arm-grasp");
    Options opt;
    armcli::add_model_options(app, opt.model);
    app.add_option("--calib", opt.calib,
                   "Calibration file (camera to base, obstacles); default: the model's built-in, "
                   "ASSUMED default")->type_name("FILE");
    app.add_option("--left-model", opt.left_model, "Tray: the left arm's model")
        ->capture_default_str()->type_name("NAME|FILE");
    app.add_option("--left-calib", opt.left_calib, "Tray: the left arm's calibration file")->type_name("FILE");
    app.add_option("--approach", opt.approach,
                   "horizontal, above or any (default: horizontal for a bottle, above for a tray, "
                   "any for a point)")
        ->check(CLI::IsMember({"horizontal", "above", "any"}));
    app.add_option("--pre-grasp", opt.pre_grasp, "Pre-grasp distance back along the approach [mm]")
        ->capture_default_str()->check(armcli::in_range(kApproachMm));
    app.add_option("--lift", opt.lift, "Lift after closing the gripper [mm]")
        ->capture_default_str()->check(armcli::in_range(kApproachMm));
    app.add_flag("--return-home", opt.return_home, "End with a transit back to home (order reversed)");
    auto* order = app.add_option("--order", opt.order, "Transit joint order, e.g. 4,2,1,3,5 (the default)")
                      ->type_name("J,J,J,J,J");
    app.add_flag("--together", opt.together, "Transit with all joints at once")->excludes(order);
    app.add_flag("--no-alternatives", opt.no_alternatives,
                 "Only the asked order and the nearest grasp configuration; fail if it collides");
    app.add_option("--clearance", opt.clearance, "Smallest allowed link-obstacle distance [mm]")
        ->capture_default_str()->check(armcli::in_range(kClearanceMm));
    app.add_option("--check-step", opt.check_step,
                   "Check paths at configurations no point moves more than this apart [mm]")
        ->capture_default_str()->check(armcli::in_range(kCheckStepMm));
    app.add_option("--speed", opt.speed, "Add speed=DEG_PER_S to every motion record")
        ->type_name("DEG_PER_S")->check(armcli::in_range(kSpeedDegS));
    app.add_flag("--base", opt.base, "Targets are in the arm's base frame (mm), not camera mm");
    app.add_flag("--explain", opt.explain, "Print the plan for a person on standard error");
    app.add_flag("--rad", opt.rad, "Write angles in radians (default degrees)");
    app.add_option("--precision", opt.precision, "Decimals printed")->capture_default_str()->check(CLI::Range(0, 17));
    app.add_flag("--print-calibration", opt.print_calibration,
                 "Print the calibration in use as a TOML file and exit");
    app.add_option("target", opt.record, "One target as arguments: bottle X Y Z | tray XL YL ZL XR YR ZR | point X Y Z");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    const char* tool = "arm-grasp";
    int status = 0;
    auto model = armcli::model_prelude(tool, opt.model, status, armcli::ModelNeed::thesis);
    if (!model) return status;
    auto calib = armcli::load_calibration(tool, opt.calib, *model);
    if (!calib) return armcli::kExitUsage;
    if (opt.print_calibration) {
        fmt::print("{}", arm::calibration_to_toml(*calib));
        return armcli::kExitOk;
    }
    arm::GraspOptions gopt;
    gopt.pre_grasp_mm = opt.pre_grasp;
    gopt.lift_mm = opt.lift;
    gopt.together = opt.together;
    gopt.alternatives = !opt.no_alternatives;
    gopt.clearance_mm = opt.clearance;
    gopt.check_step_mm = opt.check_step;
    if (!opt.order.empty()) {
        std::string err;
        if (!arm::parse_joint_order(opt.order, gopt.order, err)) {
            fmt::print(stderr, "{}: --order: {} (run 'arm-grasp --help')\n", tool, err);
            return armcli::kExitUsage;
        }
    }

    // Targets: all read first, so each plan but the last can return home for the next.
    armcli::Reporter report(tool);
    std::vector<Target> targets;
    bool rejected = false;
    const bool read = armcli::read_records(report, opt.record, [&](std::string_view rec, long line) {
        Target t;
        t.line = line;
        if (auto e = parse_target(rec, t)) {
            report.bad_record(line, *e);
            rejected = true;
            return false;
        }
        targets.push_back(t);
        return true;
    });
    if (rejected) return armcli::kExitBadRecord;
    if (!read) return armcli::kExitIo;
    std::optional<arm::Model> left_model;
    std::optional<arm::Calibration> left_calib;
    for (auto& t : targets)
        if (t.kind == "tray" && !left_model) {
            // The tray needs a pair of arms: the DC-Robot Arm's. The AI-Robot Arm is alone.
            if (model->protocol != arm::Protocol::dc && app.get_option("--left-model")->count() == 0) {
                fmt::print(stderr,
                           "{}: a tray needs two arms, and {} has no partner: use --model dc-arm "
                           "(with dc-arm-left), or name the left arm with --left-model\n",
                           tool, model->name);
                return armcli::kExitUsage;
            }
            left_model = armcli::load_model(tool, opt.left_model, armcli::ModelNeed::thesis);
            if (!left_model || armcli::refuse_model(tool, *left_model, armcli::ModelNeed::thesis))
                return armcli::kExitUsage;
            left_calib = armcli::load_calibration(tool, opt.left_calib, *left_model);
            if (!left_calib) return armcli::kExitUsage;
        }

    grasp_tool::TextOptions text{opt.rad, opt.precision, opt.speed};
    armcli::Output out;
    for (size_t k = 0; k < targets.size(); ++k) {
        const Target& t = targets[k];
        arm::GraspOptions o = gopt;
        o.return_home = opt.return_home || k + 1 < targets.size();
        if (opt.approach.empty())
            o.approach = t.kind == "bottle" ? arm::ApproachPreference::horizontal
                         : t.kind == "tray" ? arm::ApproachPreference::above
                                            : arm::ApproachPreference::any;
        else
            o.approach = opt.approach == "horizontal" ? arm::ApproachPreference::horizontal
                         : opt.approach == "above"    ? arm::ApproachPreference::above
                                                      : arm::ApproachPreference::any;
        std::vector<grasp_tool::ArmPlan> arms;
        // Tray (Table 4.6 layout): the right arm takes the right point, the left arm the left.
        struct Job { const arm::Model* m; const arm::Calibration* c; Eigen::Vector3d p; std::string tag; bool mirrored; };
        std::vector<Job> jobs;
        if (t.kind == "tray") {
            jobs.push_back({&*model, &*calib, t.points[1], "right", false});
            jobs.push_back({&*left_model, &*left_calib, t.points[0], "left", true});
        } else {
            jobs.push_back({&*model, &*calib, t.points[0], "", false});
        }
        for (const Job& j : jobs) {
            Eigen::Vector3d base = opt.base ? j.p : Eigen::Vector3d(j.c->camera_to_base * j.p);
            arm::PlanOutcome r = j.mirrored ? arm::plan_grasp_mirrored(*j.m, j.c->obstacles, base, j.c->up(), o)
                                            : arm::plan_grasp(*j.m, j.c->obstacles, base, j.c->up(), o);
            if (!r.ok) {
                report.bad_record(t.line, fmt::format("{}{}: {}", t.kind,
                                                      j.tag.empty() ? "" : " (" + j.tag + " arm)", r.message));
                if (!out.flush()) return armcli::kExitIo;
                return armcli::kExitBadRecord;
            }
            arms.push_back({j.m, j.c, r.plan, j.tag, j.p});
        }
        if (opt.explain)
            for (auto& a : arms) fmt::print(stderr, "{}", grasp_tool::explain(a, t.kind, o));
        // Step by step, the arms alternating: both arms advance through the plan together.
        size_t n = 0;
        for (auto& a : arms) n = std::max(n, a.plan.steps.size());
        for (size_t i = 0; i < n; ++i)
            for (auto& a : arms)
                if (i < a.plan.steps.size()) grasp_tool::append_step_records(out.buf(), a, i, text);
        if (!out.maybe_flush()) {
            report.error("cannot write to standard output");
            return armcli::kExitIo;
        }
    }
    if (!out.flush()) {
        report.error("cannot write to standard output");
        return armcli::kExitIo;
    }
    return armcli::kExitOk;
}
