// Part `registry`: every Dynamixel servo model armkit knows, as data.
//
// What it is: the control tables of the servo models in data/servos/ (one TOML file each,
// transcribed from the ROBOTIS e-manual), built into the library so that tools need no data
// path, with the units of data/servos/units.toml: a register by name, its raw bytes as a number
// and as a physical value (servo_model.hpp). Adding a model is adding a file there.
//
// What it may include: base, records, and toml++ to parse the files, which are compiled in as text:
// it reads no file and knows no port.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "arm/registry/servo_model.hpp"

namespace arm::registry {

//! Every model of data/servos/, in file-name order (parses the files not yet parsed).
const std::vector<ServoModel>& servo_models();
//! The units of data/servos/units.toml.
const std::vector<Unit>& units();
//! The model named `name` ("XM430-W350", case-insensitive; "MX-28(2.0)" or "MX-28-2.0"), or
//! nullptr. Parses that model's file only, the first time it is asked for.
const ServoModel* find_servo(std::string_view name);
//! The model whose model_number register reads `number` (what a PING returns), or nullptr
//! (parses the files up to the one that matches).
const ServoModel* servo_by_number(uint16_t number);
//! How many model files have been parsed so far (each one is, the first time it is asked for).
size_t parsed_model_count();
//! The unit called `name`, or nullptr.
const Unit* find_unit(std::string_view name);
//! The physical value of a register's number: number x factor, in the unit's symbol; nullopt
//! for a unit without a factor (none).
std::optional<double> physical_value(const ServoModel& model, const Register& reg, int64_t number);
//! The factor physical_value multiplies a register's signed number by: the unit's fixed factor
//! or the model's conversion entry; nullopt for a unit without one.
std::optional<double> unit_factor(const ServoModel& model, const Register& reg);
//! A model's wait before its status packets [µs] when return_delay_time holds `value`, through
//! the register's unit (2 µs per unit on every model so far); nullopt for a model without one.
std::optional<double> return_delay_us(const ServoModel& model, int64_t value);
//! The longest such wait any registry model can be set to [µs]: its return_delay_time's largest
//! value in its unit (254 x 2 µs = 508 µs). What a master waits for before it calls a line quiet.
double longest_return_delay_us();
//! The models' names, comma-separated, for messages that list what is known.
std::string servo_names();

}  // namespace arm::registry
