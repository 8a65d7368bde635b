// arm-traj's parts: its options, the writer of samples, and the timer of motion records, one
// move after another (main.cpp); --keep-times's replay of a recording (keep_times.cpp) uses
// the same writer and, for the move to the recording's start, the same timer.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "arm/base/checked_int.hpp"
#include "arm/planning/trajectory.hpp"
#include "arm/protocol/command.hpp"
#include "cli.hpp"

namespace armtraj {

//! Why `q` is not a configuration of the model: the first joint outside its limits, named.
inline std::optional<std::string> outside_limits(const arm::Model& model, const arm::JointVector& q) {
    const auto j = arm::first_joint_outside_limits(model, q);
    if (!j) return std::nullopt;
    const arm::Joint& joint = model.joints[*j];
    return fmt::format("joint {} ({}) = {:.3f} deg is outside its limits {:.1f}..{:.1f} deg", *j + 1, joint.name,
                       arm::rad_to_deg(q[*j]), arm::rad_to_deg(joint.min), arm::rad_to_deg(joint.max));
}

struct Options {
    armcli::ModelOptions model;
    std::string profile = "trapezoid";
    double rate = 50;
    std::optional<double> max_speed, max_accel;
    std::vector<double> from;
    bool keep_times = false;
    // --smooth [ms]: a recording's angles are whole servo units, and at 100 Hz one unit more or
    // less in 10 ms reads as an acceleration beyond the model's (XM430-W350: 0.088 deg, 880 deg/s^2
    // against openmanipulator-x's 600); averaged over 60 ms (6 records at 100 Hz) the steps vanish.
    double smooth_ms = 60;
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
    bool hinted = false;  // the hint that t= is ignored was given

    // One record; false (reported) when it is not a motion record or leaves the limits.
    bool take(std::string_view rec, long line) {
        arm::motion::Command c;
        if (auto e = arm::motion::parse_command(rec, opt.rad, c, arm::motion::record_shape(model))) {
            report.bad_record(line, *e);
            return false;
        }
        if (c.t_ms && !hinted) {
            hinted = true;
            fmt::print(stderr, "arm-traj: hint: the records' t= are ignored, each record is planned as its own "
                               "move; --keep-times replays them at their times\n");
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
        if (auto e = outside_limits(model, goal)) {
            report.bad_record(line, *e);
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

}  // namespace armtraj
