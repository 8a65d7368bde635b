// One servo model of the registry: its control table as data (data/servos/NAME.toml, transcribed
// from the ROBOTIS e-manual), with the conversions from raw register values to physical units.
// The file format is data/servos/README.md; the units and their factors data/servos/units.toml.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace arm::registry {

//! A line rate within 3 % of a servo's own is understood: e-manual, the baud-rate includes
//! ("Less than 3% of the baud rate error margin will not affect to UART communication").
inline constexpr double kBaudTolerance = 0.03;

enum class Access : uint8_t { read_only, read_write };
//! EEPROM registers keep their value over power-off and are write-locked (EepromLock says how).
enum class Area : uint8_t { eeprom, ram };
//! How raw bytes become a number.
enum class Encoding : uint8_t {
    unsigned_int,  //!< the bytes as an unsigned integer
    signed_int,    //!< two's complement of the register's size
    sign_bit10,    //!< Protocol 1.0 speeds and loads: bits 0-9 magnitude, bit 10 set = negative (CW)
    offset_2048,   //!< MX 1.0 current: value - 2048
};
//! What write-locks the EEPROM area.
enum class EepromLock : uint8_t {
    torque_enable,  //!< X series, MX 2.0, XL-320: EEPROM writes refused while torque is on
    lock,           //!< AX, RX, MX 1.0: refused once `lock` is written 1, until power-off
};

struct Register {
    std::string name;  //!< snake_case, the same on every model: goal_position
    uint16_t address = 0;
    uint8_t size = 1;  //!< bytes, little-endian
    Access access = Access::read_write;
    Area area = Area::ram;
    std::optional<int64_t> default_value;  //!< nullopt where the e-manual prints '-'
    int64_t min = 0, max = 0;              //!< the value's range, inclusive (decode_value)
    std::string unit;                      //!< a name of data/servos/units.toml
    Encoding encoding = Encoding::unsigned_int;
    std::string description;               //!< a few words, "" where the file gives none
    //! Another register of the same model whose value bounds this one's at write time (the
    //! e-manual's "-Velocity Limit(44) ~ Velocity Limit(44)"): written values outside
    //! [-limit, +limit] (limit) or [limit_min, limit_max] get the data-limit error. "" = none.
    std::string limit;
    std::string limit_min, limit_max;
    //! A register of bit flags (Shutdown, Hardware Error Status, Alarm LED): each named bit,
    //! bit number -> name ("overheating"), as the model's page lists them. Empty otherwise.
    std::map<int, std::string> flags;
    bool writable() const { return access == Access::read_write; }
};

//! One value of a model's operating_mode register (X series, MX 2.0).
struct OperatingMode {
    int value = 0;            //!< the operating_mode register's value
    std::string name;         //!< "current", "velocity", "position", "extended_position", "current_based_position", "pwm"
    std::string goal;         //!< the register the mode follows: "goal_current", "goal_velocity", "goal_position", "goal_pwm"
    bool position_limits = false;  //!< goal_position's limit_min/limit_max apply in this mode (position mode only)
};

//! The multi-turn mode of a Protocol 1.0 MX (e-manual, _includes/en/dxl/control_table_mx_angle_limit.md):
//! in force while both angle limits hold `angle_limits`; goal_position then takes
//! goal_min..goal_max, and multi_turn_offset and resolution_divider apply.
struct MultiTurn {
    int64_t angle_limits = 0;  //!< the value of cw_angle_limit and ccw_angle_limit that selects it
    int64_t goal_min = 0, goal_max = 0;  //!< goal_position's range in the mode [raw units]
};

struct ServoModel {
    std::string name;  //!< as the e-manual writes it: "XM430-W350", "MX-28(2.0)"
    uint16_t model_number = 0;
    int protocol = 1;     //!< 1 or 2
    std::string source;   //!< the e-manual page transcribed
    EepromLock eeprom_lock = EepromLock::torque_enable;
    std::map<std::string, double, std::less<>> conversion;  //!< per-model unit factors
    std::vector<Register> registers;                        //!< in address order
    //! baud_rate register value -> line rate [bit/s], as the e-manual lists them.
    std::map<int64_t, int> baud_rates;
    //! For Protocol 1.0 models: bit/s = baud_clock / (value + 1) for any value (0 = none: only the list).
    int baud_clock = 0;
    std::vector<OperatingMode> operating_modes;  //!< empty for models without operating_mode
    //! The e-manual's No Load Speed [rpm] and the supply voltage it is given at [V]: the speed of
    //! a Protocol 1.0 moving_speed of 0 (no speed control), which no other value exceeds. 0 = not given.
    double no_load_rpm = 0;
    double no_load_volts = 0;
    //! Protocol 1.0: whether the model answers BULK_READ (0x92), each listed servo in the order of
    //! the request (the file's `bulk_read = true`); false for the models that answer it with the
    //! instruction error, and for 2.0 models (whose BULK_READ is part of every 2.0 firmware).
    bool bulk_read = false;
    std::optional<MultiTurn> multi_turn;  //!< Protocol 1.0 MX: the multi-turn mode; nullopt elsewhere
    //! XL-320: the control_mode value of joint mode, where goal_position holds the servo (any
    //! other value is wheel mode); nullopt for models whose mode is set otherwise.
    std::optional<int64_t> joint_control_mode;

    //! By name (goal_position; also "Goal Position", "goal-position"), or nullptr.
    const Register* find(std::string_view name) const;
    //! The register starting at `address`, or nullptr.
    const Register* at(uint16_t address) const;
    //! The register one of whose bytes is `address`, or nullptr for a gap.
    const Register* covering(uint16_t address) const;
    //! One past the last register's last byte: the size of the control table [bytes].
    uint16_t table_size() const;
    //! The line rate of a baud_rate value: the list, else the clock formula; nullopt when neither.
    std::optional<int> baud_of(int64_t value) const;
    //! The value whose rate is `bps` (within 3 %: e-manual, "less than 3 % ... will not affect"), or nullopt.
    std::optional<int64_t> baud_value_for(int bps) const;
    const OperatingMode* mode(int value) const;  //!< nullptr for a value the model does not have
};

//! A registry file that is not a valid model: the message names the file, the register and the
//! field.
class RegistryError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

//! A unit: how a register's number becomes a physical value (data/servos/units.toml).
struct Unit {
    std::string name;
    std::string symbol;                 //!< "deg", "rpm", "mA", ""
    std::optional<double> fixed_factor; //!< the same on every model (time_2us: 2)
    std::string conversion_key;         //!< else the model's conversion entry holding it
};

//! Parses units.toml's text. Throws RegistryError.
std::vector<Unit> parse_units_toml(std::string_view text, const std::string& origin);
//! Parses one model file's text, checking its registers' units against `units`. Throws
//! RegistryError naming `origin`, the register and the field.
ServoModel parse_servo_toml(std::string_view text, const std::string& origin,
                            std::span<const Unit> units);

//! The value a register's raw bytes hold, the one its min..max bound: two's complement for a
//! signed register, the raw bits otherwise; nullopt when `bytes` is not `size` long (or the
//! register is longer than 4 bytes).
//! Inline: the decoders call it for every register of every packet.
inline std::optional<int64_t> decode_value(const Register& reg, std::span<const uint8_t> bytes) {
    if (bytes.size() != reg.size || reg.size > 4) return std::nullopt;
    uint64_t raw = 0;
    for (size_t i = 0; i < bytes.size(); ++i) raw |= static_cast<uint64_t>(bytes[i]) << (8 * i);
    if (reg.encoding != Encoding::signed_int) return static_cast<int64_t>(raw);
    const uint64_t sign = uint64_t{1} << (8 * reg.size - 1);
    return static_cast<int64_t>(raw ^ sign) - static_cast<int64_t>(sign);
}
//! The signed number a value stands for, what the unit's factor multiplies: sign_bit10 and
//! offset_2048 unpacked, other encodings unchanged.
int64_t signed_number(const Register& reg, int64_t value);
//! A flags register's value as its bits' names, lowest bit first, joined by '|'
//! ("overheating|overload"), a set bit the page does not name as "bitN"; "none" for 0.
std::string flag_text(const Register& reg, int64_t value);
//! The raw bytes that hold `value`, little-endian; nullopt when it is outside min..max.
std::optional<std::vector<uint8_t>> encode_value(const Register& reg, int64_t value);

}  // namespace arm::registry
