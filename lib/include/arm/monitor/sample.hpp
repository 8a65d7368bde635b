// One look at one servo: a READ of its watch plan's span, and the values it gave.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "arm/base/time.hpp"
#include "arm/monitor/watch_plan.hpp"
#include "arm/transport/bus_master.hpp"

namespace arm::monitor {

enum class SampleState {
    ok,        //!< the servo answered with every byte asked for
    no_reply,  //!< nothing intact came back (after the master's retries)
    short_reply,  //!< a status without the data (a 2.0 status with an error number may come so)
    port_failed,  //!< the port failed: the monitor stops
};

std::string_view to_string(SampleState s);

struct Sample {
    int id = 0;
    Nanos t = 0;  //!< when the READ was sent, from the monitor's start [ns]
    SampleState state = SampleState::no_reply;
    std::uint8_t status_error = 0;  //!< the status packet's error byte
    //! The raw number of each quantity (kQuantities order); nullopt where the model has none or
    //! the READ failed.
    std::array<std::optional<int64_t>, kQuantityCount> raw{};
    std::string problem;  //!< what went wrong, for every state but ok
};

//! The values of the plan's registers in `data`, the bytes read from plan.first_address on.
Sample decode_sample(const WatchPlan& plan, std::uint8_t status_error, std::span<const std::uint8_t> data);

//! The READ packet of the plan in the servo's protocol (its model's: 1 or 2).
std::vector<std::uint8_t> watch_read_packet(const WatchPlan& plan);

//! One READ of the plan's span over `master` (of the servo's protocol), decoded.
Sample poll_servo(BusMaster& master, const WatchPlan& plan);

//! What is wrong with the servo by its own account: the set bits of hardware_error_status by the
//! model's names (overheating|overload), for Protocol 1.0 the status error byte's bits, for 2.0
//! an error number of the status; "" when nothing is.
std::string fault_text(const WatchPlan& plan, const Sample& sample);

}  // namespace arm::monitor
