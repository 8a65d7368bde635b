#include "arm/protocol/reply_errors.hpp"

#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"

namespace arm::protocol {

std::string error_names(Protocol protocol, uint8_t error) {
    if (protocol == Protocol::dynamixel2) return dxl2::error_text(error);
    return protocol == Protocol::dc ? dc::error_names(error) : dxl::error_names(error);
}

uint8_t failing_error_bits(Protocol protocol, uint8_t error) {
    // Protocol 2.0: the error number and the alert bit (a hardware error) both fail.
    return protocol == Protocol::dc ? static_cast<uint8_t>(error & ~dc::kErrMotorDisabled) : error;
}

bool reports_corrupt_request(Protocol protocol, uint8_t error) {
    // Protocol 2.0: bits 0-6 are a number, 3 the CRC error (dxl2::ErrorNumber::crc).
    if (protocol == Protocol::dynamixel2) return dxl2::error_number(error) == dxl2::ErrorNumber::crc;
    const uint8_t bit = protocol == Protocol::dc ? uint8_t(dc::kErrChecksum) : uint8_t(dxl::kErrChecksum);
    return (error & bit) != 0;
}

}  // namespace arm::protocol
