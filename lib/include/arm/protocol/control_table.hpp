// The RX-64 control table (ROBOTIS e-manual, RX-64 "Control Table of EEPROM/RAM Area") as the
// servo registry holds it (data/servos/RX-64.toml, read through arm/registry): the encoder looks
// names up and rejects out-of-range values or writes to read-only registers, the decoder
// annotates values with units, and the bus simulator builds a servo's memory from it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "arm/protocol/rx64_registers.hpp"
#include "arm/registry/servo_model.hpp"

namespace arm::dxl {

enum class Access : uint8_t { read_only, read_write };
enum class Area : uint8_t { eeprom, ram };  //!< EEPROM keeps values over power cycles

//! How a raw value reads in physical units (for annotations).
enum class Unit : uint8_t {
    none,         //!< plain number or code
    position,     //!< 300/1023 deg per unit (0..1023 over 300°)
    speed_rpm,    //!< 0.111 rpm per unit; moving_speed 0 = no speed control (full speed)
    signed_speed, //!< bits 0-9 magnitude ×0.111 rpm, bit 10 direction (1 = CW)
    signed_load,  //!< bits 0-9 magnitude ×1/1023 of max torque, bit 10 direction (1 = CW)
    torque,       //!< fraction of maximum torque, 1023 = 100 %
    voltage,      //!< 0.1 V per unit
    celsius,      //!< °C
    delay_us,     //!< 2 µs per unit (return delay time)
    baud,         //!< bit/s = units::baud_clock / (value + 1)
};

// The register addresses (arm::dxl::addr::goal_position, ...), addr::ram_start, kRx64TableSize
// and kRx64ModelNumber: generated from data/servos/RX-64.toml by cmake/Rx64Registers.cmake, so
// that code acting on one register names it at compile time and the file stays the one source.
//! The units of the raw values (e-manual; the factors from the registry file), for the printers,
//! the simulator and the model.
namespace units {
inline constexpr int position_max = limits::goal_position_max;  //!< raw position of the far end
inline constexpr int position_range_deg = static_cast<int>(conversion::position_span_deg);  //!< 0..position_max spans 300°
inline constexpr int rpm_per_speed_unit_thousandths =
    static_cast<int>(conversion::velocity_rpm_per_unit * 1000 + 0.5);  // 111
inline constexpr double rpm_per_speed_unit = rpm_per_speed_unit_thousandths / 1000.0;  // 0.111
inline constexpr int magnitude_mask = 0x3FF;       //!< bits 0-9 of present speed / load (sign_bit10)
inline constexpr int direction_bit = 0x400;        //!< bit 10: 1 = CW (towards smaller positions)
inline constexpr double volts_per_unit = conversion::voltage_v_per_unit;
inline constexpr int delay_us_per_unit = 2;        //!< return delay time (units.toml: time_2us)
inline constexpr int baud_clock = kRx64BaudClock;  //!< baud = baud_clock / (value + 1): RX-64.toml's baud_clock
//! A line rate within 3 % of the servo's own is understood (the registry's one statement of it).
inline constexpr double baud_tolerance = registry::kBaudTolerance;
}  // namespace units

//! What a tool that sends packets (arm-send's request guard, request_guard.hpp) makes of writes to
//! a register.
enum class Safety : uint8_t {
    none,        //!< not checked beyond the servo's own range
    limited,     //!< checked on the value a write leaves there (joint limits, tandem agreement...)
    addressing,  //!< how the servo is reached (id, baud rate): a write would take it off the model
};

struct Register {
    uint8_t address = 0;
    uint8_t size = 1;  //!< bytes, little-endian
    std::string_view name;  //!< snake_case, as in motion-command records: goal_position
    Access access = Access::read_write;
    Area area = Area::ram;
    int min = 0;  //!< smallest value a write may set (read-only: smallest value read)
    int max = 0;  //!< moving_speed: 2047, its wheel-mode range (joint mode takes 0..1023)
    Unit unit = Unit::none;
    std::optional<int> default_value;  //!< factory value; nullopt where the e-manual says "-"
    std::string_view description;
    Safety safety = Safety::none;
};

//! Every register, in address order (data/servos/RX-64.toml, parsed at the first call).
std::span<const Register> rx64_control_table();
//! By name (goal_position) or nullptr. Also accepts the e-manual's spelling with spaces or
//! dashes in any case ("Goal Position", "goal-position").
const Register* find_register(std::string_view name);
//! The register starting at `address`, or nullptr (also for the high byte of a 2-byte one).
const Register* register_at(uint8_t address);
//! The register covering `address` (its first or second byte), or nullptr for reserved bytes.
const Register* register_covering(uint8_t address);

//! Register named by a name or a decimal / 0x-hex address that starts a register.
const Register* resolve_register(std::string_view name_or_address);

//! nullopt when `value` may be written to the register, else why not ("read-only", "outside
//! 0..1023").
std::optional<std::string> check_write_value(const Register& reg, long value);

//! A control table as far as it is known: one byte per address (0..kRx64TableSize - 1), nullopt
//! where unknown. A simulated servo knows all of its own; a tool knows what it wrote and read.
using TableImage = std::array<std::optional<uint8_t>, kRx64TableSize>;

//! The value `reg` holds in `image`, nullopt when one of its bytes is unknown.
std::optional<int> register_value(const Register& reg, const TableImage& image);

//! One register a write touches and the value the write leaves there: its bytes from the write,
//! the others (a write of one byte of a 2-byte register) from the table before it.
struct TouchedRegister {
    const Register* reg = nullptr;
    std::optional<int> value;  //!< nullopt when a byte not written is unknown
    bool whole = true;         //!< the write covers every byte of it
};
//! The registers a WRITE of `data` at `address` touches, in address order, over `before`; or why
//! the write is no write of the table (no data, an address past the table or reserved).
std::optional<std::string> touched_registers(uint8_t address, std::span<const uint8_t> data,
                                             const TableImage& before, std::vector<TouchedRegister>& out);

//! Checks a WRITE of `data` starting at `address` the way a servo sees it, over its table
//! `before`: every byte must be in the table, no read-only byte, and every register it touches
//! in range on the value it leaves there. A write of one byte of a 2-byte register is taken (the
//! e-manual does not forbid it; the worst case for a safety check) and checked with the other
//! byte as `before` holds it. nullopt = fine.
std::optional<std::string> check_write(uint8_t address, std::span<const uint8_t> data, const TableImage& before);

//! A whole table as an image with every byte known.
TableImage known_image(std::span<const uint8_t, kRx64TableSize> memory);

//! The physical reading of a raw value ("150.1 deg", "11.1 rpm", "12.3 V"), "" for Unit::none.
std::string format_unit(const Register& reg, int raw);

//! The factory memory image of an RX-64 with `id` (model number 64, firmware version
//! `firmware`, defaults for everything; goal position and present values 0 until the simulator
//! sets them; torque limit = max torque).
std::array<uint8_t, kRx64TableSize> rx64_default_memory(uint8_t id = 1, uint8_t firmware = 0x18);

}  // namespace arm::dxl
