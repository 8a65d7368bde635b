// Sampling the joints at a rate (what arm-record does between its options and its output): each
// sample waits for its slot on the rate schedule (arm/base/rate_schedule.hpp), takes every
// joint's position with one PositionReader::read() (the fewest transactions the protocol has,
// one after the other: the bus is never held longer than one transaction, and between samples
// not at all), and turns the raw positions into joint values. It keeps what the end-of-run
// summary says: the rate achieved, the slots missed (a sample that overran its period skips
// them), per servo the sample times it did not answer, and what went wrong (problem_log.hpp).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "arm/base/rate_schedule.hpp"
#include "arm/monitor/joint_source.hpp"
#include "arm/monitor/position_reader.hpp"
#include "arm/monitor/problem_log.hpp"
#include "arm/monitor/time_runs.hpp"
#include "arm/transport/timed_pacer.hpp"

namespace arm::monitor {

struct RecordedSample {
    Nanos t = 0;  //!< when its read started, from the first sample's start [ns]
    //! When its read started on CLOCK_MONOTONIC, the clock every process of the machine shares
    //! (arm-record --clock monotonic: a follower measures its latency against it) [ns].
    Nanos monotonic = 0;
    //! The joint values [rad, mm for a prismatic joint]; nullopt when a servo gave no value.
    std::optional<std::vector<double>> q;
    PositionSample sample;
    //! sample.problem is the first of its kind (ProblemLog): the tool says it at once.
    bool new_problem = false;
};

class Recorder {
public:
    Recorder(Transport& transport, JointSource source, const setup::LinkOptions& link, Nanos period,
             ReadPreference preference = ReadPreference::fast);

    //! Waits for the next slot and takes its sample; nullopt when `stopped` said so first.
    std::optional<RecordedSample> next(const std::function<bool()>& stopped = {});
    //! The slot the next sample is due at, from the first sample [ns].
    Nanos due() const { return schedule_.due(); }

    const JointSource& source() const { return source_; }
    const PositionReader& reader() const { return reader_; }
    const RateSchedule& schedule() const { return schedule_; }
    //! The slots no sample was taken at (its sample came later).
    const TimeRuns& missed() const { return missed_; }
    //! Per servo of source().read: the sample times it gave no value at.
    const std::vector<TimeRuns>& silent() const { return silent_; }
    //! What went wrong with the samples that had a problem, by kind.
    const ProblemLog& problems() const { return problems_; }
    //! Samples with every joint's value.
    std::int64_t complete() const { return complete_; }
    //! From the first sample's start to the last one's end [ns].
    Nanos elapsed() const { return last_end_; }

    //! "N samples of J joints in S s: R Hz achieved of H Hz; missed sample times: ...;" and a
    //! "id I gave no position at: ..." for each servo that did not always answer, and
    //! "problems: ..." (ProblemLog::text) when a sample had one.
    std::string summary() const;

private:
    Transport& transport_;
    JointSource source_;
    PositionReader reader_;
    RateSchedule schedule_;
    TimedPacer pacer_;
    TimeRuns missed_;
    std::vector<TimeRuns> silent_;
    ProblemLog problems_;
    std::int64_t complete_ = 0;
    Nanos start_ = 0, last_end_ = 0;
};

}  // namespace arm::monitor
