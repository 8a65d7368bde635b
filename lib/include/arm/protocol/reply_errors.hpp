// Whether a reply's error byte makes it a failure, and its bits by name, for the model's
// protocol: what a tool that sends packets reports.
#pragma once

#include <cstdint>
#include <string>

#include "arm/model/model.hpp"

namespace arm::protocol {

//! The error names of a reply of `protocol` (dxl::error_names, dxl2::error_text or dc::error_names).
std::string error_names(Protocol protocol, uint8_t error);

//! The bits of a reply's error byte that make it a failure. DC bit 20 (motor disabled) is the
//! controller's state, answered to every request while the torque is off: not a failure.
uint8_t failing_error_bits(Protocol protocol, uint8_t error);

//! Whether a reply's error byte says the request reached the device corrupt (the checksum bit:
//! RX-64 0x10, DC 0x08; Protocol 2.0 the error number 3). The device did not execute the request, so such a status is no answer
//! to it: the request is sent again.
bool reports_corrupt_request(Protocol protocol, uint8_t error);

}  // namespace arm::protocol
