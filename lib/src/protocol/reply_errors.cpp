#include "arm/protocol/reply_errors.hpp"

#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"

namespace arm::protocol {

std::string error_names(Protocol protocol, uint8_t error) {
    return protocol == Protocol::dc ? dc::error_names(error) : dxl::error_names(error);
}

uint8_t failing_error_bits(Protocol protocol, uint8_t error) {
    return protocol == Protocol::dc ? static_cast<uint8_t>(error & ~dc::kErrMotorDisabled) : error;
}

bool reports_corrupt_request(Protocol protocol, uint8_t error) {
    const uint8_t bit = protocol == Protocol::dc ? uint8_t(dc::kErrChecksum) : uint8_t(dxl::kErrChecksum);
    return (error & bit) != 0;
}

}  // namespace arm::protocol
