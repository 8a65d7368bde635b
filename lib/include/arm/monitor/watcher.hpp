// The servos being watched on one line, each through its own setup::Session (a bus master of
// its protocol that knows its model), polled one READ each per refresh.
#pragma once

#include <memory>
#include <vector>

#include "arm/monitor/sample.hpp"
#include "arm/transport/scan.hpp"
#include "arm/transport/servo_setup.hpp"

namespace arm::monitor {

class Watcher {
public:
    //! Watches `servos` (identified by setup::identify or found by scan::scan) on `transport`.
    Watcher(Transport& transport, const std::vector<setup::Servo>& servos, const setup::LinkOptions& link);

    const std::vector<WatchPlan>& plans() const { return plans_; }
    //! One READ of every servo, in id order; each sample's t is `t` [ns] plus when its READ went
    //! out after the first. Stops at the first port failure (that sample says so).
    std::vector<Sample> poll_all(Nanos t);

private:
    Transport& transport_;
    std::vector<std::unique_ptr<setup::Session>> sessions_;
    std::vector<WatchPlan> plans_;
};

//! The servos of a scan (scan::Found) as setup::Servo records, those of models the registry
//! does not know left out.
std::vector<setup::Servo> servos_of(const std::vector<scan::Found>& found);

}  // namespace arm::monitor
