// --protocol and --servo: a protocol and a registry servo when there is no arm (arm-packet-encode
// and arm-packet-decode), and the one rule combining them with --model; and the exit status of a
// servo set-up's outcome, the same in every tool that sets servos up (arm-servo, arm-record).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <string_view>

#include "arm/model/model.hpp"
#include "arm/registry/servo_model.hpp"
#include "arm/transport/servo_setup.hpp"

namespace armcli {

struct ServoOptions {
    std::string protocol;  //!< "" (unset), dxl1, dxl2, dc (arm-packet-decode also: auto)
    std::string servo;     //!< a registry name, "" = none
    const CLI::Option* protocol_option = nullptr;
};

//! Adds --servo MODEL (any registry name, checked after parsing by servo_of).
void add_servo_option(CLI::App& app, ServoOptions& opts);

//! The protocol of a --protocol name: dxl1, dxl2, dc; nullopt for another.
std::optional<arm::Protocol> protocol_named(std::string_view name);

//! The servo --servo names, nullptr when it is not given; on a name the registry does not hold,
//! prints "TOOL: --servo NAME: no such servo (known: ...)" and sets `bad`.
const arm::registry::ServoModel* servo_of(std::string_view tool, const ServoOptions& opts, bool& bad);

//! The exit status of a setup::Status (docs/cli.md, "Exit statuses"): ok 0; refused 1 (a request
//! refused before anything was sent, as a rejected record or packet is); no_reply 4; io_error 3;
//! device_error 5.
int exit_of(arm::setup::Status status);

}  // namespace armcli
