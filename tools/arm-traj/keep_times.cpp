#include "keep_times.hpp"

#include <cmath>

namespace armtraj {

namespace {

// What --keep-times reads, for its messages.
std::string expected_record(int joints) { return fmt::format("expected timed joint records q1 .. q{} t=MS", joints); }

}  // namespace

std::optional<std::string> Replay::check(const arm::motion::Command& c, double t_s) const {
    const int n = arm::joint_count(model_);
    if (c.kind != arm::motion::Kind::move)
        return fmt::format("'{}' is not supported in keep-times mode ({})", arm::motion::to_string(c.kind),
                           expected_record(n));
    if (c.arm != arm::motion::Side::unspecified)
        return fmt::format("arm= is not supported in keep-times mode ({})", expected_record(n));
    if (c.speed) return fmt::format("speed= is not supported in keep-times mode (the records' t= set the speed)");
    if (!c.t_ms) return fmt::format("no t=MS: --keep-times needs the time of every record ({})", expected_record(n));
    if (!path_.empty() && !(t_s - path_.back().t >= arm::kMinWaypointSpacing))
        return fmt::format("t={} is not after the previous record's t={} (expected strictly increasing times, "
                           "at least {:g} ms apart)",
                           arm::shortest_text(*c.t_ms), arm::shortest_text(path_.back().t * 1e3),
                           arm::kMinWaypointSpacing * 1e3);
    if (static_cast<double>(path_.size()) >= arm::kMaxTimedWaypoints)
        return fmt::format("more than {:.0e} timed records, the most --keep-times holds (arm::kMaxTimedWaypoints): "
                           "split the recording",
                           arm::kMaxTimedWaypoints);
    return std::nullopt;
}

bool Replay::take(std::string_view rec, long line) {
    arm::motion::Command c;
    if (auto e = arm::motion::parse_command(rec, opt_.rad, c, arm::motion::record_shape(model_))) {
        report_.bad_record(line, *e);
        return false;
    }
    arm::TimedWaypoint w{c.t_ms.value_or(0) * 1e-3, arm::JointVector::Zero(arm::joint_count(model_))};
    for (int j = 0; j < c.q.size() && j < w.q.size(); ++j) w.q[j] = c.q[static_cast<size_t>(j)];
    auto e = check(c, w.t);
    if (!e) e = outside_limits(model_, w.q);
    if (e) {
        report_.bad_record(line, *e);
        return false;
    }
    if (path_.empty()) first_line_ = line;
    last_line_ = line;
    path_.push_back(w);
    return true;
}

bool Replay::finish() {
    if (path_.empty()) return true;
    // The recording moves in: held once (twice while it is smoothed).
    const arm::RetimeResult r = arm::retime_path(std::move(path_), limits_, {.smooth_window = opt_.smooth_ms * 1e-3});
    path_.clear();
    if (!r.ok()) {  // take() refused what retime_path would; a last guard
        report_.bad_record(last_line_, r.error);
        return false;
    }
    const double span = r.path.back().t - r.path.front().t;  // [s]
    const double samples = span / timer_.quantum;
    if (!(samples <= arm::kMaxReplaySamples)) {
        report_.bad_record(last_line_, fmt::format("the recording takes {:.3g} s, {:.3g} samples at {} Hz, more than "
                                                   "the {:.0e} one replay may write: lower --rate",
                                                   span, samples, opt_.rate, arm::kMaxReplaySamples));
        return false;
    }
    // To the recording's start by a planned move; when the arm is there, that sample alone.
    arm::motion::Command to_start;
    to_start.kind = arm::motion::Kind::move;
    to_start.q.n = static_cast<int>(r.path.front().q.size());
    for (int j = 0; j < to_start.q.n; ++j) to_start.q[static_cast<size_t>(j)] = r.path.front().q[j];
    ArmState& st = timer_.arms.try_emplace("", timer_.start).first->second;
    if (!timer_.move(to_start, "", st, first_line_)) return false;
    tell_stretches(r);
    write_recording(r, timer_.now);
    return true;
}

void Replay::write_recording(const arm::RetimeResult& r, double start) {
    const double origin = r.path.front().t, span = r.path.back().t - origin, dt = timer_.quantum;  // [s]
    // Samples on the rate's grid after the first waypoint, then the last waypoint at its own time.
    // A grid sample closer to the end than half the output's resolution (t= in whole us) would
    // print with the end's t=: the end alone is written.
    const long n =
        arm::checked_round<long>(std::ceil((span - arm::kMinWaypointSpacing / 2) / dt - 1e-9)).value_or(0);
    for (long k = 1; k < n; ++k) writer_.sample(start + k * dt, arm::sample_path(r.path, origin + k * dt), "");
    if (span > 0) writer_.sample(start + span, arm::sample_path(r.path, r.path.back().t), "");
    timer_.now = start + span;
    timer_.arms[""].q = r.path.back().q;
}

void Replay::tell_stretches(const arm::RetimeResult& r) const {
    if (r.stretched_segments == 0) return;
    const double ms = r.added_time * 1e3;
    fmt::print(stderr, "arm-traj: --keep-times: {} of {} segments slowed to the joint limits, +{} ms\n",
               r.stretched_segments, r.segments, ms >= 1 ? fmt::format("{:.0f}", ms) : fmt::format("{:.3f}", ms));
}

}  // namespace armtraj
