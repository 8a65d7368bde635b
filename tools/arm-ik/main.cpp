// arm-ik: position, approach or pose records in, joint records out (docs/kinematics.md): the
// closed form for the thesis arms, numeric IK for any other serial chain.

#include <cmath>

#include "arm/kinematics/fk.hpp"
#include "arm_ik.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

using armik::Options;

void add_options(CLI::App& app, Options& opt) {
    armcli::add_urdf_model_options(app, opt.model);
    armcli::add_format_options(app, opt.format);
    app.add_option("--seed", opt.seed,
                   "Joint values the first record's answer should be nearest to, one per joint of the "
                   "model (degrees, mm for a prismatic joint; default all 0); the numbers after them are "
                   "the record")
        ->expected(1, arm::kMaxJoints)
        ->allow_extra_args(false)
        ->type_name("Q1..QN")
        ->check(armcli::in_range(arm::records::kAngleOption));
    app.add_flag("--all", opt.all,
                 "Pose records: write every exact solution (up to four), nearest the seed first; with "
                 "the numeric solver, any record: every distinct solution its restarts find");
    app.add_option("--swivel", opt.swivel,
                   "Closed form, position and approach records: pin the elbow's swivel about the "
                   "shoulder-to-target line (0 = elbow highest)")
        ->type_name("DEG")
        ->check(armcli::in_range(arm::records::kAngleOption));
    app.add_option("--roll", opt.roll,
                   "Closed form, position and approach records: set q5 (default: keep the seed's q5)")
        ->type_name("DEG")
        ->check(armcli::in_range(arm::records::kAngleOption));
    app.add_option("--solver", opt.solver,
                   "auto: the closed form for a model of the thesis's structure, numeric IK for any "
                   "other; closed or numeric to choose")
        ->check(CLI::IsMember({"auto", "closed", "numeric"}))
        ->capture_default_str();
    app.add_option("--task", opt.task,
                   "What to solve for: pose, approach (position and the tool's z axis) or position; "
                   "default the record's (12, 6 or 3 numbers). A record must carry the task's numbers")
        ->check(CLI::IsMember({"pose", "approach", "position"}));
    static constexpr arm::NumberRange kTimeoutMs{0, 60000, "ms"};
    app.add_option("--timeout-ms", opt.timeout_ms,
                   fmt::format("Numeric solver: the time budget per record, restarts included (default {} ms, "
                               "or none with --restarts)",
                               arm::NumericIkOptions{}.timeout_ms))
        ->type_name("MS")
        ->check(armcli::in_range(kTimeoutMs));
    app.add_option("--restarts", opt.restarts,
                   "Numeric solver: restart from random joint values at most N times per record: the same "
                   "answers on any machine at any load")
        ->type_name("N")
        ->check(CLI::Range(0, 100000));
    app.add_option("target", opt.record,
                   "One record as arguments: x y z, x y z ax ay az, or a 12-number pose");
}

// The solver, the seed and the numeric budget; false (after "arm-ik: why") on a usage error.
bool set_up(armik::Context& ctx, Options& opt, arm::JointVector& seed) {
    const arm::Model& model = ctx.model;
    const int n = arm::joint_count(model);
    const bool thesis = arm::has_thesis_structure(model);
    ctx.closed_form = opt.solver == "closed" || (opt.solver == "auto" && thesis);
    if (ctx.closed_form && armcli::refuse_model("arm-ik", model, armcli::ModelNeed::thesis)) return false;
    if (!ctx.closed_form && (opt.swivel || opt.roll)) {
        fmt::print(stderr, "arm-ik: --swivel and --roll are the closed form's; model {} is solved numerically\n",
                   arm::printable_text(model.name));
        return false;
    }
    // --seed takes up to kMaxJoints numbers: those past the model's joints begin the record.
    if (opt.seed.size() > static_cast<size_t>(n)) {
        std::vector<std::string> rest;
        for (size_t i = static_cast<size_t>(n); i < opt.seed.size(); ++i) rest.push_back(fmt::format("{}", opt.seed[i]));
        opt.record.insert(opt.record.begin(), rest.begin(), rest.end());
        opt.seed.resize(static_cast<size_t>(n));
    }
    if (!opt.seed.empty() && opt.seed.size() != static_cast<size_t>(n)) {
        fmt::print(stderr, "arm-ik: --seed: {} values for the {} joints of model {} (run 'arm-ik --help')\n",
                   opt.seed.size(), n, arm::printable_text(model.name));
        return false;
    }
    seed = opt.seed.empty() ? arm::JointVector::Zero(n) : armcli::joint_values(model, opt.seed, opt.format.rad);
    ctx.chain = arm::chain_of_model(model);
    if (opt.restarts) {
        ctx.numeric.max_restarts = *opt.restarts;
        // A count alone is the budget (the same answers at any load), unless a time is given too:
        // 10^9 ms (11 days) stands for no time limit and still fits the clock's integer ns.
        ctx.numeric.timeout_ms = 1e9;
    }
    if (opt.timeout_ms) ctx.numeric.timeout_ms = *opt.timeout_ms;
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Inverse kinematics: reads position records 'x y z' (mm), approach records "
        "'x y z ax ay az' or 12-number pose records, and writes joint records 'q1 .. qn' "
        "(degrees unless --rad, mm for a prismatic joint). The thesis arms get the closed form: "
        "the solution nearest the seed within the joint limits (least sum of squared joint "
        "changes); a point leaves the elbow's swivel and q5 free, the answer is the nearest member "
        "of the whole family, q5 the seed's. Any other model gets numeric IK (damped least squares "
        "from the seed, restarted from random joint values within the limits). The seed is "
        "--seed for the first record and then each previous answer, so a stream of points gives "
        "a continuous path. One record may be given as arguments.",
        "arm-ik"};
    armcli::configure_app(app, "arm-ik");
    Options opt;
    add_options(app, opt);
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;

    int status = 0;
    auto model = armcli::model_prelude("arm-ik", opt.model, status);
    if (!model) return status;

    const double to_rad = opt.format.rad ? 1.0 : arm::kPi / 180.0;
    armik::Context ctx{*model, opt, true, {}, {}, {}, 1.0 / to_rad};
    if (opt.swivel) ctx.ik.swivel = *opt.swivel * to_rad;
    if (opt.roll) ctx.ik.roll = *opt.roll * to_rad;
    arm::JointVector seed;
    if (!set_up(ctx, opt, seed)) return armcli::kExitUsage;

    armcli::Reporter report("arm-ik");
    armcli::Output out;
    std::vector<double> values;
    return armcli::answer_records(report, out, opt.record, [&](std::string_view record, std::string& error) {
        armik::Target t;
        t.values = &values;
        if (!armik::read_target(ctx, record, t, error)) return false;
        return ctx.closed_form ? armik::answer_closed(ctx, t, seed, out.buf(), error)
                               : armik::answer_numeric(ctx, t, seed, out.buf(), error);
    });
}
