// The simulated bus as a port in this process (--port sim): the model's devices on a simulated
// clock, so that waiting costs no wall time and round trips are those of the wire.
#pragma once

#include <cstdint>
#include <vector>

#include "arm/model/model.hpp"
#include "arm/sim/bus.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/transport/port.hpp"

namespace arm {

//! Options of the in-process simulated bus (the same bus arm-bus-sim serves over a pty).
struct SimPortOptions {
    std::uint32_t seed = 1;     //!< fault injection seed
    double drop = 0;            //!< probability a reply is lost
    double corrupt = 0;         //!< probability a reply has one bit flipped
    double delay_ms = 0;        //!< extra delay before every reply [ms]
    std::vector<int> dead;      //!< ids that never answer
    bool echo = false;          //!< the adapter echoes what the host sends
};

//! In-process simulator backend (transport/sim.cpp) running the model's simulated bus on a
//! simulated clock, at the model's baud rate (or `baud` when > 0).
OpenResult open_sim(const Model& model, int baud, const SimPortOptions& options = {});

//! The same backend over registry servos (arm-bus-sim --servos' bus, sim/servo_bus.hpp) at
//! `baud` [bit/s]; the port is named "sim".
OpenResult open_sim_servos(const std::vector<sim::ServoGroup>& groups, int baud, const SimPortOptions& options = {});

//! The same backend over a bus the caller keeps (and may look into: a test that checks the
//! simulated servos' tables); `bus` must outlive the transport.
std::unique_ptr<Transport> sim_transport(sim::Bus& bus, std::string name);

}  // namespace arm
