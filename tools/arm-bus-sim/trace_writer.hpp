// arm-bus-sim --trace FILE: the simulated arm's joint history, sampled off its servos
// (arm/sim/joint_probe.hpp) and written as the timed joint records arm-record writes.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "arm/model/model.hpp"
#include "arm/sim/joint_probe.hpp"

namespace armsim {

class TraceWriter {
public:
    //! A trace of the joints `probe` reads (of `model`) into the file at `path` (created or
    //! truncated); null and `error` (why) when the file cannot be opened.
    static std::unique_ptr<TraceWriter> open(const std::string& path, arm::sim::JointProbe probe,
                                             const arm::Model& model, std::string& error);
    TraceWriter(std::FILE* file, arm::sim::JointProbe probe, const arm::Model& model);
    TraceWriter(const TraceWriter&) = delete;
    TraceWriter& operator=(const TraceWriter&) = delete;
    ~TraceWriter();
    //! One record of the joints now, at the bus's time `t` [ns]; written out at once, so that the
    //! file can be read while the simulator runs.
    void sample(arm::Nanos t);
    //! Closes the file; false when a write failed.
    bool close();

private:
    std::FILE* file_;
    arm::sim::JointProbe probe_;
    arm::Model model_;
    bool ok_ = true;
};

}  // namespace armsim
