// A bus of registry servos, as `arm-bus-sim --servos MODEL:IDS[,MODEL:IDS...]` names them: any
// Protocol 2.0 model of the registry (Dxl2Servo) and the RX-64 (Rx64Servo), on one line.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "arm/base/time.hpp"
#include "arm/registry/servo_model.hpp"
#include "arm/sim/bus.hpp"

namespace arm::sim {

//! Servos of one model, by id.
struct ServoGroup {
    const registry::ServoModel* model = nullptr;
    std::vector<int> ids;
    int baud = 0;  //!< the rate their Baud Rate registers are set for [bit/s]; 0 = the bus's
};

//! Parses "XM430-W350:1-4,XL330-M288:5" (ids: a number or a range A-B; a bare number or range
//! after a comma adds to the model before it: "XM430-W350:1,3,XL330-M288:5"; "@BAUD" after a
//! model's ids sets their rate: "XM430-W350:1-2@57600"). Returns the
//! groups, or an empty list with `error` naming the part that is wrong (an unknown model, an id
//! outside 0..252, an id given twice to servos of one protocol, a model the simulator has no
//! servo for, a rate the model does not list).
std::vector<ServoGroup> parse_servo_list(std::string_view text, std::string& error);

//! A hardware error to raise on one servo at a time: arm-bus-sim --fault ID:FLAG[+FLAG...][@S].
struct ServoFault {
    int id = 0;
    uint8_t bits = 0;  //!< hardware_error_status bits, by the model's flag names
    Nanos at = 0;      //!< from the bus's start [ns]
};

//! Parses "2:overheating@1.5" (several separated by commas; flags joined by '+'; no @S: at once)
//! against the servos of `groups`: the id must be a Protocol 2.0 servo there, each flag a name of
//! its model's hardware_error_status bits. Empty list and `error` set when anything is wrong.
std::vector<ServoFault> parse_fault_list(std::string_view text, const std::vector<ServoGroup>& groups, std::string& error);

//! Whether the simulator has a servo for `model`: every Protocol 2.0 model, and every 1.0 model
//! whose registry file gives its no-load speed (all of data/servos/).
bool servo_simulated(const registry::ServoModel& model);

//! A bus holding the groups' servos, each resting in the middle of its position span, torque
//! off, its baud rate register set for its group's rate, else options.baud; `faults` scheduled on
//! their servos.
std::unique_ptr<Bus> make_servo_bus(const std::vector<ServoGroup>& groups, const BusOptions& options,
                                    const std::vector<ServoFault>& faults = {});

}  // namespace arm::sim
