#include "servo_cli.hpp"

#include <fmt/format.h>

#include "arm/base/number_range.hpp"
#include "arm/registry/registry.hpp"
#include "exit_codes.hpp"

namespace armcli {

void add_servo_option(CLI::App& app, ServoOptions& opts) {
    app.add_option("--servo", opts.servo,
                   "Servo model of the registry whose control table names the registers "
                   "(XM430-W350, AX-12A, MX-28(2.0), ...: data/servos/); its protocol is the "
                   "default of --protocol")
        ->type_name("MODEL");
}

std::optional<arm::Protocol> protocol_named(std::string_view name) {
    if (name == "dxl1") return arm::Protocol::dynamixel1;
    if (name == "dxl2") return arm::Protocol::dynamixel2;
    if (name == "dc") return arm::Protocol::dc;
    return std::nullopt;
}

const arm::registry::ServoModel* servo_of(std::string_view tool, const ServoOptions& opts, bool& bad) {
    bad = false;
    if (opts.servo.empty()) return nullptr;
    const auto* s = arm::registry::find_servo(opts.servo);
    if (!s) {
        bad = true;
        fmt::print(stderr, "{}: --servo {}: no such servo (known: {})\n", tool,
                   arm::printable_quote(opts.servo), arm::registry::servo_names());
    }
    return s;
}

int exit_of(arm::setup::Status status) {
    using arm::setup::Status;
    switch (status) {
        case Status::ok: return kExitOk;
        case Status::refused: return kExitBadRecord;
        case Status::no_reply: return kExitNoReply;
        case Status::io_error: return kExitIo;
        case Status::device_error: return kExitDeviceError;
    }
    return kExitIo;
}

}  // namespace armcli
