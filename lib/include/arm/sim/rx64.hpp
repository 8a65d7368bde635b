// A simulated RX-64 servo (ROBOTIS e-manual, RX-64): the Protocol 1.0 servo of dxl1_servo.hpp
// with the RX-64's registry model, as the thesis arm's simulated bus builds it.
#pragma once

#include <cstdint>

#include "arm/sim/dxl1_servo.hpp"

namespace arm::sim {

//! A simulated ROBOTIS RX-64 (data/servos/RX-64.toml): see Dxl1Servo for what it does.
class Rx64Servo final : public Dxl1Servo {
public:
    //! Servo with `id` resting at raw position `position` (0..1023), torque off, its baud-rate
    //! register set for `baud` [bit/s] (as on an assembled arm), return delay honoured or not.
    Rx64Servo(std::uint8_t id, int position, int baud, bool honor_return_delay);
};

}  // namespace arm::sim
