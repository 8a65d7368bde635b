// arm-traj: motion-command records in (as arm-grasp writes them), timed joint trajectories out:
// each move becomes a synchronised trapezoidal (or quintic) profile within the joints' speed and
// acceleration limits, sampled at --rate Hz into records with t= (ms), which arm-packet-encode
// --format hex carries onto its packet lines for arm-send to send at those times.
#include <unistd.h>

#include <map>

#include "arm/base/checked_int.hpp"
#include "arm/planning/trajectory.hpp"
#include "arm/protocol/command.hpp"
#include "cli.hpp"
#include "record_loop.hpp"
#include "records.hpp"
#include "trajectory_limits.hpp"

namespace {

// The ranges of the options (docs/cli.md "Numbers"); the samples a move may take are bounded
// apart (arm::kMaxSamplesPerMove).
constexpr arm::NumberRange kRateHz{1, 10000, "Hz"};
constexpr arm::NumberRange kMaxSpeedDegS = arm::above(0, 1e5, "deg/s");
constexpr arm::NumberRange kMaxAccelDegS2 = arm::above(0, 1e7, "deg/s^2");

struct Options {
    armcli::ModelOptions model;
    std::string profile = "trapezoid";
    double rate = 50;
    std::optional<double> max_speed, max_accel;
    std::vector<double> from;
    bool csv = false, rad = false;
    int precision = 3;
};

// Where an arm is: its n joints (home, all 0, until --from or a record moves them) and its gripper.
struct ArmState {
    arm::JointVector q;
    double gripper = 0;
};

class Writer {
public:
    //! `joints`: the model's n, the joint values of every sample.
    Writer(const Options& o, armcli::Output& out, int joints) : opt_(o), out_(out), joints_(joints) {
        if (opt_.csv) {
            fmt::format_to(std::back_inserter(out_.buf()), "t_ms,arm");
            for (const char* k : {"q", "v", "a"})
                for (int j = 1; j <= joints_; ++j) fmt::format_to(std::back_inserter(out_.buf()), ",{}{}", k, j);
            out_.buf().push_back('\n');
        }
    }
    void angle(double rad, bool sep_comma) {
        out_.buf().push_back(sep_comma ? ',' : ' ');
        armcli::append_number(out_.buf(), opt_.rad ? rad : arm::rad_to_deg(rad), opt_.precision);
    }
    void time(double t_s) {
        // Whole milliseconds print without decimals; rates that do not divide 1000 get 3.
        double ms = std::round(t_s * 1e6) / 1e3;
        const auto whole = arm::checked_round<long long>(ms);
        if (whole && std::abs(ms - static_cast<double>(*whole)) < 1e-9)
            fmt::format_to(std::back_inserter(out_.buf()), "{}", *whole);
        else
            fmt::format_to(std::back_inserter(out_.buf()), "{:.3f}", ms);
    }
    void sample(double t_s, const arm::JointState& st, const std::string& tag) {
        auto& b = out_.buf();
        if (opt_.csv) {
            time(t_s);
            fmt::format_to(std::back_inserter(b), ",{}", tag);
            for (int j = 0; j < joints_; ++j) angle(st.q[j], true);
            for (int j = 0; j < joints_; ++j) angle(st.v[j], true);
            for (int j = 0; j < joints_; ++j) angle(st.a[j], true);
        } else {
            for (int j = 0; j < joints_; ++j) {
                if (j) b.push_back(' ');
                armcli::append_number(b, opt_.rad ? st.q[j] : arm::rad_to_deg(st.q[j]), opt_.precision);
            }
            fmt::format_to(std::back_inserter(b), " t=");
            time(t_s);
            if (!tag.empty()) fmt::format_to(std::back_inserter(b), " arm={}", tag);
        }
        b.push_back('\n');
        // A long move streams: its samples leave in blocks instead of piling up in memory.
        written_ = out_.maybe_flush() && written_;
    }
    //! False once writing standard output failed.
    bool written() const { return written_; }
    void gripper(double t_s, const std::string& word, const std::string& tag) {
        if (opt_.csv) return;  // the CSV holds joint samples only
        fmt::format_to(std::back_inserter(out_.buf()), "gripper {} t=", word);
        time(t_s);
        if (!tag.empty()) fmt::format_to(std::back_inserter(out_.buf()), " arm={}", tag);
        out_.buf().push_back('\n');
    }

private:
    const Options& opt_;
    armcli::Output& out_;
    int joints_;
    bool written_ = true;
};

// Times the records one after another, each arm (arm= tag) from where its last record left it.
struct Timer {
    const arm::Model& model;
    const Options& opt;
    armcli::Reporter& report;
    Writer& writer;
    arm::JointLimits base_limits;
    arm::Profile profile;
    double quantum;  // [s] the sample period
    ArmState start;
    std::map<std::string, ArmState> arms;
    double now = 0;  // [s] one clock for all arms: records run one after another

    // One record; false (reported) when it is not a motion record or leaves the limits.
    bool take(std::string_view rec, long line) {
        arm::motion::Command c;
        if (auto e = arm::motion::parse_command(rec, opt.rad, c, arm::motion::record_shape(model))) {
            report.bad_record(line, *e);
            return false;
        }
        const std::string tag = c.arm == arm::motion::Side::right  ? "right"
                                : c.arm == arm::motion::Side::left ? "left"
                                                                   : "";
        ArmState& st = arms.try_emplace(tag, start).first->second;
        if (c.kind == arm::motion::Kind::gripper) {
            gripper(c, tag, st);
            return true;
        }
        if (c.kind == arm::motion::Kind::move || c.kind == arm::motion::Kind::joint)
            return move(c, tag, st, line);
        report.bad_record(line, fmt::format("'{}' is not a motion record (expected move / q1..q{}, joint J DEG "
                                            "or gripper open|close|DEG)",
                                            arm::motion::to_string(c.kind), arm::joint_count(model)));
        return false;
    }

    void gripper(const arm::motion::Command& c, const std::string& tag, ArmState& st) {
        double target = c.gripper == arm::motion::GripperTarget::open    ? model.gripper.open
                        : c.gripper == arm::motion::GripperTarget::close ? model.gripper.close
                                                                         : c.angle;
        writer.gripper(now, c.gripper == arm::motion::GripperTarget::open    ? "open"
                            : c.gripper == arm::motion::GripperTarget::close ? "close"
                                                                             : fmt::format("{:.3f}", opt.rad ? target : arm::rad_to_deg(target)),
                       tag);
        // The gripper's travel at its speed limit, in whole samples: the joints hold.
        double travel = std::abs(target - st.gripper) / model.gripper.max_speed;
        now += std::ceil(travel / quantum - 1e-9) * quantum;
        st.gripper = target;
    }

    bool move(const arm::motion::Command& c, const std::string& tag, ArmState& st, long line) {
        arm::JointVector goal = st.q;
        if (c.kind == arm::motion::Kind::move)
            for (int j = 0; j < c.q.size(); ++j) goal[j] = c.q[static_cast<size_t>(j)];
        else
            goal[c.joint - 1] = c.angle;
        if (auto j = arm::first_joint_outside_limits(model, goal)) {
            report.bad_record(line,
                              fmt::format("joint {} ({}) = {:.3f} deg is outside its limits {:.1f}..{:.1f} deg",
                                          *j + 1, model.joints[*j].name, arm::rad_to_deg(goal[*j]),
                                          arm::rad_to_deg(model.joints[*j].min), arm::rad_to_deg(model.joints[*j].max)));
            return false;
        }
        arm::JointLimits limits = base_limits;
        if (c.speed)
            for (int j = 0; j < limits.max_speed.size(); ++j) limits.max_speed[j] = std::min(limits.max_speed[j], *c.speed);
        arm::Segment seg = arm::plan_segment(st.q, goal, limits, profile, 0, quantum);
        const double samples = seg.duration / quantum;
        if (!(samples <= arm::kMaxSamplesPerMove)) {  // NaN too
            report.bad_record(line, fmt::format("the move takes {:.3g} s, {:.3g} samples at {} Hz, more than "
                                                "the {:.0e} one move may take: raise speed= or --max-speed, "
                                                "or lower --rate",
                                                seg.duration, samples, opt.rate, arm::kMaxSamplesPerMove));
            return false;
        }
        const long n = arm::checked_round<long>(samples).value_or(0);
        if (n == 0) writer.sample(now, arm::evaluate(seg, 0), tag);  // already there: say so once
        for (long k = 1; k <= n; ++k)
            writer.sample(now + k * quantum, arm::evaluate(seg, k == n ? seg.duration : k * quantum), tag);
        now += n * quantum;
        st.q = goal;
        return true;
    }
};

}  // namespace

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
        "separate state per arm.",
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
    bool written = true;
    // A bad record stops the run: later records would start from a state it did not reach.
    const bool read = armcli::read_records(report, {}, [&](std::string_view rec, long line) {
        if (!timer.take(rec, line)) return false;
        written = out.end_record() && writer.written();
        return written;
    }, &out);
    if (!read) return armcli::kExitIo;
    if (!written || !out.flush()) {
        report.error("cannot write to standard output");
        return armcli::kExitIo;
    }
    return report.rejected() ? armcli::kExitBadRecord : armcli::kExitOk;
}
