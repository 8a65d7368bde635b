// arm-traj: motion-command records in (as arm-grasp writes them), timed joint trajectories out:
// each move becomes a synchronised trapezoidal (or quintic) profile within the joints' speed and
// acceleration limits, sampled at --rate Hz into records with t= (ms), which arm-packet-encode
// --format hex carries onto its packet lines for arm-send to send at those times.
#include <unistd.h>

#include "keep_times.hpp"
#include "record_loop.hpp"
#include "records.hpp"
#include "traj.hpp"
#include "trajectory_limits.hpp"

namespace {

// The ranges of the options (docs/cli.md "Numbers"); the samples a move may take are bounded
// apart (arm::kMaxSamplesPerMove).
constexpr arm::NumberRange kRateHz{1, 10000, "Hz"};
constexpr arm::NumberRange kMaxSpeedDegS = arm::above(0, 1e5, "deg/s");
constexpr arm::NumberRange kMaxAccelDegS2 = arm::above(0, 1e7, "deg/s^2");
constexpr arm::NumberRange kSmoothMs{0, 10000, "ms"};

}  // namespace

using armtraj::ArmState, armtraj::Options, armtraj::Replay, armtraj::Timer, armtraj::Writer;

int main(int argc, char** argv) {
    CLI::App app{
        "Times motion-command records (move / q1..qn of the model's n joints, joint J DEG, gripper ...; as arm-grasp "
        "writes them) into joint trajectories: every move is a trapezoidal velocity profile per "
        "joint within the model's max_speed and max_accel (or --max-speed / --max-accel), "
        "synchronised so all joints arrive together, or a quintic polynomial (zero velocity and "
        "acceleration at both ends). Samples at --rate Hz are written as 'q1 .. qn t=MS' "
        "records (arm-packet-encode --format hex keeps each t=MS on its packet lines, and arm-send "
        "--input hex sends them at those times), or with --csv as t_ms, q, velocity and acceleration "
        "columns for plotting. A record's speed= lowers that move's speed limit; arm= keeps a "
        "separate state per arm. With --keep-times the records are a recording ('q1 .. qn t=MS', as "
        "arm-record writes them) replayed at its times: reached from the start by a planned move, "
        "linear between records, a stretch slowed only where a joint would pass its speed or "
        "acceleration limit.",
        "arm-traj"};
    armcli::configure_app(app, "arm-traj");
    Options opt;
    armcli::add_urdf_model_options(app, opt.model);
    app.add_option("--profile", opt.profile, "trapezoid or quintic")
        ->capture_default_str()->check(CLI::IsMember({"trapezoid", "quintic"}));
    app.add_option("--rate", opt.rate, "Samples per second [Hz]")->capture_default_str()->check(armcli::in_range(kRateHz));
    app.add_option("--max-speed", opt.max_speed, "Speed limit of every joint, at most the model's [deg/s]")
        ->type_name("DEG_PER_S")->check(armcli::in_range(kMaxSpeedDegS));
    app.add_option("--max-accel", opt.max_accel,
                   "Acceleration limit of every joint, at most the model's [deg/s²]; needed for a URDF model, which has none")
        ->type_name("DEG_PER_S2")->check(armcli::in_range(kMaxAccelDegS2));
    app.add_option("--from", opt.from, "Start configuration q1..qn, one value per joint (default home, all 0)")->expected(1, arm::kMaxJoints)->type_name("Q")
        ->check(armcli::in_range(arm::records::kAngleOption));
    auto* keep = app.add_flag("--keep-times", opt.keep_times,
                              fmt::format("Replay timed joint records 'q1 .. qn t=MS' at their times, slowed only to "
                                          "keep the limits (a recording of arm-record; at most {:.0e} records)",
                                          arm::kMaxTimedWaypoints));
    app.add_option("--smooth", opt.smooth_ms, "With --keep-times: centred moving average over this window, against the whole servo units a recording's angles step by; 0 = none [ms]")
        ->type_name("MS")->capture_default_str()->check(armcli::in_range(kSmoothMs))->needs(keep);
    app.add_flag("--csv", opt.csv, "Write CSV: t_ms,arm,q1..qn,v1..vn,a1..an (deg, deg/s, deg/s²)");
    app.add_flag("--rad", opt.rad, "Angles in radians, in and out (default degrees)");
    app.add_option("--precision", opt.precision, "Decimals printed")->capture_default_str()->check(CLI::Range(0, 17));
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    int status = 0;
    auto model = armcli::model_prelude("arm-traj", opt.model, status, armcli::ModelNeed::records);
    if (!model) return status;
    const int joints = arm::joint_count(*model);
    if (!opt.from.empty() && static_cast<int>(opt.from.size()) != joints) {
        fmt::print(stderr, "arm-traj: --from: model {} has {} joints, --from gives {} values (run 'arm-traj --help')\n",
                   model->name, joints, opt.from.size());
        return armcli::kExitUsage;
    }
    std::string no_limit;
    const auto base_limits = armcli::trajectory_limits(*model, opt.max_speed, opt.max_accel, no_limit);
    if (!base_limits) {
        fmt::print(stderr, "arm-traj: {} (run 'arm-traj --help')\n", no_limit);
        return armcli::kExitUsage;
    }
    const arm::Profile profile = opt.profile == "quintic" ? arm::Profile::quintic : arm::Profile::trapezoid;
    const double quantum = 1.0 / opt.rate;
    ArmState start;
    start.q = arm::JointVector::Zero(joints);
    start.gripper = model->gripper.open;
    for (size_t j = 0; j < opt.from.size(); ++j) start.q[j] = opt.rad ? opt.from[j] : arm::deg_to_rad(opt.from[j]);

    armcli::Reporter report("arm-traj");
    armcli::Output out;
    out.set_line_buffered(isatty(STDIN_FILENO));
    Writer writer(opt, out, joints);
    Timer timer{*model, opt, report, writer, *base_limits, profile, quantum, start, {}, 0.0};
    Replay replay(*model, opt, report, timer, writer, *base_limits);
    bool written = true;
    // A bad record stops the run: later records would start from a state it did not reach. A
    // recording is written once it is whole, so a bad record of it means no output at all.
    const bool read = armcli::read_records(report, {}, [&](std::string_view rec, long line) {
        if (opt.keep_times) return replay.take(rec, line);
        if (!timer.take(rec, line)) return false;
        written = out.end_record() && writer.written();
        return written;
    }, &out);
    if (!read) return armcli::kExitIo;
    if (opt.keep_times && !report.rejected() && replay.finish()) written = writer.written();
    if (!written || !out.flush()) {
        report.error("cannot write to standard output");
        return armcli::kExitIo;
    }
    return report.rejected() ? armcli::kExitBadRecord : armcli::kExitOk;
}
