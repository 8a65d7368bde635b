// arm-traj --keep-times: a recording ('q1 .. qn t=MS' records, as arm-record writes them)
// replayed with its timing. Every record is checked as it is read (its line named), the whole
// recording is held (at most arm::kMaxTimedWaypoints records), and at the end it is retimed
// within the joint limits (arm::retime_path), reached from the start state by a planned move,
// and sampled at --rate from there.
#pragma once

#include <string_view>
#include <vector>

#include "arm/planning/timed_path.hpp"
#include "traj.hpp"

namespace armtraj {

class Replay {
public:
    //! `limits`: the model's, lowered by --max-speed / --max-accel.
    Replay(const arm::Model& model, const Options& opt, armcli::Reporter& report, Timer& timer, Writer& writer,
           const arm::JointLimits& limits)
        : model_(model), opt_(opt), report_(report), timer_(timer), writer_(writer), limits_(limits) {}

    //! One record; false (reported, naming `line`) when it is not a timed joint record within
    //! the limits, or comes too late, too early or too many.
    bool take(std::string_view rec, long line);
    //! Writes the move to the recording's start and the recording; false when reported.
    bool finish();

private:
    std::optional<std::string> check(const arm::motion::Command& c, double t_s) const;
    void write_recording(const arm::RetimeResult& r, double start);
    void tell_stretches(const arm::RetimeResult& r) const;

    const arm::Model& model_;
    const Options& opt_;
    armcli::Reporter& report_;
    Timer& timer_;
    Writer& writer_;
    arm::JointLimits limits_;
    std::vector<arm::TimedWaypoint> path_;
    long first_line_ = 0, last_line_ = 0;
};

}  // namespace armtraj
