// A device on the simulated bus: the interface the RX-64 servo and the DC joint controller
// implement, stepped in simulated time by the bus.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "arm/base/time.hpp"

namespace arm::sim {

inline constexpr Nanos kNever = INT64_MAX;

//! One device on the bus. The bus calls, in simulated time that never goes backwards:
//! advance_to(t) to run the device's own time (motion, control ticks) up to t; on_byte() for
//! every byte on the line that the device did not send itself (requests from the host and the
//! other devices' replies: a DC controller's reply slot waits for the one before it);
//! take_tx() for the bytes it wants to send now, which the bus puts on the line back to back.
class Device {
public:
    virtual ~Device() = default;
    //! For messages and logs: "RX-64 id 3".
    virtual std::string label() const = 0;
    //! The bus ids the device answers to now (the RX-64's ID register can change).
    virtual std::vector<int> ids() const = 0;
    //! Runs the device's time forward to t [ns].
    virtual void advance_to(Nanos t) = 0;
    //! A byte whose stop bit ended at t [ns] (the device has been advanced to t).
    virtual void on_byte(std::uint8_t byte, Nanos t) = 0;
    //! Bytes ready to go on the line at t (after advance_to(t)); empty when none. One call
    //! returns one transmission (a reply packet), which fault injection treats as a unit.
    virtual std::vector<std::uint8_t> take_tx(Nanos t) = 0;
    //! The earliest time > the last advance at which the device must be advanced because it may
    //! start sending or change state; kNever when it only reacts to bytes.
    virtual Nanos next_event() const = 0;
    //! The line rate the device's UART runs at now [bit/s]; 0 (the default) = whatever rate the
    //! line carries. The bus hands the device only bytes sent at a rate it understands
    //! (rates_match).
    virtual int line_rate() const { return 0; }
};

}  // namespace arm::sim
