// The simulated RX-64 servo (rx64.hpp): the registry's RX-64 on the Protocol 1.0 servo.
#include "arm/sim/rx64.hpp"

#include "arm/registry/registry.hpp"

namespace arm::sim {

Rx64Servo::Rx64Servo(std::uint8_t id, int position, int baud, bool honor_return_delay)
    : Dxl1Servo(*registry::find_servo("RX-64"), id, position, baud, honor_return_delay) {}

}  // namespace arm::sim
