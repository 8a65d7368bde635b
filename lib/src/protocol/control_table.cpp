#include "arm/protocol/control_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "arm/records/tokens.hpp"

namespace arm::dxl {

namespace {

using A = Access;
using R = Area;
using U = Unit;
using S = Safety;

// ROBOTIS e-manual, RX-64 (emanual.robotis.com/docs/en/dxl/rx/rx-64): address, size, access and
// initial value as tabled there; ranges from the register descriptions of the AX/RX
// Protocol 1.0 series. Addresses 10, 19-23 and 45 are reserved.
constexpr Register kTable[] = {
    {addr::model_number, 2, "model_number", A::read_only, R::eeprom, 0, 65535, U::none, 64, "model number (64 = RX-64)"},
    {addr::firmware_version, 1, "firmware_version", A::read_only, R::eeprom, 0, 255, U::none, std::nullopt, "firmware version"},
    {addr::id, 1, "id", A::read_write, R::eeprom, 0, 253, U::none, 1, "servo id on the bus (0xFE = broadcast)", S::addressing},
    {addr::baud_rate, 1, "baud_rate", A::read_write, R::eeprom, 0, 254, U::baud, 34, "baud = 2,000,000 / (value + 1); 34 = 57,142 bit/s, 1 = 1 Mbit/s", S::addressing},
    {addr::return_delay_time, 1, "return_delay_time", A::read_write, R::eeprom, 0, 254, U::delay_us, 250, "delay before a status packet, 2 us per unit"},
    {addr::cw_angle_limit, 2, "cw_angle_limit", A::read_write, R::eeprom, 0, 1023, U::position, 0, "clockwise angle limit (both limits 0 = wheel mode)", S::limited},
    {addr::ccw_angle_limit, 2, "ccw_angle_limit", A::read_write, R::eeprom, 0, 1023, U::position, 1023, "counter-clockwise angle limit", S::limited},
    {addr::temperature_limit, 1, "temperature_limit", A::read_write, R::eeprom, 0, 150, U::celsius, 80, "highest internal temperature"},
    {addr::min_voltage_limit, 1, "min_voltage_limit", A::read_write, R::eeprom, 50, 250, U::voltage, 60, "lowest input voltage, 0.1 V per unit"},
    {addr::max_voltage_limit, 1, "max_voltage_limit", A::read_write, R::eeprom, 50, 250, U::voltage, 190, "highest input voltage, 0.1 V per unit"},
    {addr::max_torque, 2, "max_torque", A::read_write, R::eeprom, 0, 1023, U::torque, 1023, "torque limit copied to torque_limit at power-on", S::limited},
    {addr::status_return_level, 1, "status_return_level", A::read_write, R::eeprom, 0, 2, U::none, 2, "0 = answer PING only, 1 = also READ, 2 = every instruction"},
    {addr::alarm_led, 1, "alarm_led", A::read_write, R::eeprom, 0, 127, U::none, 36, "error bits that blink the LED"},
    {addr::shutdown, 1, "shutdown", A::read_write, R::eeprom, 0, 127, U::none, 36, "error bits that switch the torque off"},
    {addr::torque_enable, 1, "torque_enable", A::read_write, R::ram, 0, 1, U::none, 0, "1 = motor torque on"},
    {addr::led, 1, "led", A::read_write, R::ram, 0, 1, U::none, 0, "1 = LED on"},
    {addr::cw_compliance_margin, 1, "cw_compliance_margin", A::read_write, R::ram, 0, 255, U::position, 1, "allowed position error, CW side"},
    {addr::ccw_compliance_margin, 1, "ccw_compliance_margin", A::read_write, R::ram, 0, 255, U::position, 1, "allowed position error, CCW side"},
    {addr::cw_compliance_slope, 1, "cw_compliance_slope", A::read_write, R::ram, 1, 254, U::none, 32, "torque ramp near the goal, CW side"},
    {addr::ccw_compliance_slope, 1, "ccw_compliance_slope", A::read_write, R::ram, 1, 254, U::none, 32, "torque ramp near the goal, CCW side"},
    {addr::goal_position, 2, "goal_position", A::read_write, R::ram, 0, 1023, U::position, std::nullopt, "target position, 0.29 deg per unit (512 = centre)", S::limited},
    {addr::moving_speed, 2, "moving_speed", A::read_write, R::ram, 0, 1023, U::speed_rpm, std::nullopt, "speed towards the goal, 0.111 rpm per unit; 0 = full speed without control", S::limited},
    {addr::torque_limit, 2, "torque_limit", A::read_write, R::ram, 0, 1023, U::torque, 1023, "torque limit (initial value = max_torque)", S::limited},
    {addr::present_position, 2, "present_position", A::read_only, R::ram, 0, 1023, U::position, std::nullopt, "present position"},
    {addr::present_speed, 2, "present_speed", A::read_only, R::ram, 0, 2047, U::signed_speed, std::nullopt, "present speed, bit 10 = CW"},
    {addr::present_load, 2, "present_load", A::read_only, R::ram, 0, 2047, U::signed_load, std::nullopt, "present load, bit 10 = CW"},
    {addr::present_voltage, 1, "present_voltage", A::read_only, R::ram, 0, 255, U::voltage, std::nullopt, "input voltage, 0.1 V per unit"},
    {addr::present_temperature, 1, "present_temperature", A::read_only, R::ram, 0, 255, U::celsius, std::nullopt, "internal temperature"},
    {addr::registered, 1, "registered", A::read_only, R::ram, 0, 1, U::none, 0, "1 = a REG_WRITE waits for ACTION"},
    {addr::moving, 1, "moving", A::read_only, R::ram, 0, 1, U::none, 0, "1 = moving towards the goal"},
    {addr::lock, 1, "lock", A::read_write, R::ram, 0, 1, U::none, 0, "1 = EEPROM locked until power-off"},
    {addr::punch, 2, "punch", A::read_write, R::ram, 32, 1023, U::torque, 32, "minimum current to the motor"},
};

}  // namespace

std::span<const Register> rx64_control_table() { return kTable; }

const Register* find_register(std::string_view name) {
    for (const auto& r : kTable)
        if (records::same_name(name, r.name)) return &r;
    return nullptr;
}

const Register* register_at(uint8_t address) {
    // A table by address: the decoder looks up every register field of every packet.
    static const std::array<const Register*, 256> by_address = [] {
        std::array<const Register*, 256> t{};
        for (const auto& r : kTable) t[r.address] = &r;
        return t;
    }();
    return by_address[address];
}

const Register* register_covering(uint8_t address) {
    for (const auto& r : kTable)
        if (address >= r.address && address < r.address + r.size) return &r;
    return nullptr;
}

const Register* resolve_register(std::string_view s) {
    if (const Register* r = find_register(s)) return r;
    int base = 10;
    if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        s.remove_prefix(2);
        base = 16;
    }
    unsigned v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
    if (ec != std::errc() || p != s.data() + s.size() || s.empty() || v > 255) return nullptr;
    return register_at(static_cast<uint8_t>(v));
}

std::optional<std::string> check_write_value(const Register& reg, long value) {
    if (reg.access == Access::read_only) return fmt::format("{} is read-only", reg.name);
    if (value < reg.min || value > reg.max)
        return fmt::format("{} = {} is outside {}..{}", reg.name, value, reg.min, reg.max);
    return std::nullopt;
}

std::optional<int> register_value(const Register& reg, const TableImage& image) {
    int v = 0;
    for (unsigned i = 0; i < reg.size; ++i) {
        const std::optional<uint8_t> byte = image[reg.address + i];
        if (!byte) return std::nullopt;
        v |= int(*byte) << (8 * i);
    }
    return v;
}

std::optional<std::string> touched_registers(uint8_t address, std::span<const uint8_t> data,
                                             const TableImage& before, std::vector<TouchedRegister>& out) {
    if (data.empty()) return "no data to write";
    if (address + data.size() > kRx64TableSize)
        return fmt::format("write of {} bytes at address {} runs past the table (addresses 0..{})", data.size(),
                           int(address), kRx64TableSize - 1);
    TableImage after = before;
    for (size_t i = 0; i < data.size(); ++i) after[address + i] = data[i];
    const unsigned end = address + unsigned(data.size());
    for (unsigned a = address; a < end;) {
        const Register* r = register_covering(static_cast<uint8_t>(a));
        if (!r) return fmt::format("address {} is not in the RX-64 control table", a);
        out.push_back({r, register_value(*r, after), r->address >= address && r->address + r->size <= end});
        a = r->address + r->size;
    }
    return std::nullopt;
}

std::optional<std::string> check_write(uint8_t address, std::span<const uint8_t> data, const TableImage& before) {
    std::vector<TouchedRegister> touched;
    if (auto e = touched_registers(address, data, before, touched)) return e;
    for (const TouchedRegister& t : touched) {
        if (!t.value) return fmt::format("{}: a byte not written is unknown", t.reg->name);
        if (auto e = check_write_value(*t.reg, *t.value)) return e;
    }
    return std::nullopt;
}

TableImage known_image(std::span<const uint8_t, kRx64TableSize> memory) {
    TableImage image;
    std::copy(memory.begin(), memory.end(), image.begin());
    return image;
}

std::string format_unit(const Register& reg, int raw) {
    switch (reg.unit) {
        case Unit::none: return {};
        case Unit::position:
            return fmt::format("{:.1f} deg", raw * double(units::position_range_deg) / units::position_max);
        case Unit::speed_rpm:
            if (reg.address == addr::moving_speed && raw == 0) return "full speed";
            return fmt::format("{:.1f} rpm", raw * units::rpm_per_speed_unit);
        case Unit::signed_speed:
            return fmt::format("{}{:.1f} rpm", (raw & units::direction_bit) ? "CW " : "CCW ",
                               (raw & units::magnitude_mask) * units::rpm_per_speed_unit);
        case Unit::signed_load:
            return fmt::format("{}{:.1f} %", (raw & units::direction_bit) ? "CW " : "CCW ",
                               (raw & units::magnitude_mask) * 100.0 / units::position_max);
        case Unit::torque: return fmt::format("{:.1f} %", raw * 100.0 / units::position_max);
        case Unit::voltage: return fmt::format("{:.1f} V", raw * units::volts_per_unit);
        case Unit::celsius: return fmt::format("{} C", raw);
        case Unit::delay_us: return fmt::format("{} us", raw * units::delay_us_per_unit);
        case Unit::baud: return fmt::format("{} bit/s", units::baud_clock / (raw + 1));
    }
    return {};
}

std::array<uint8_t, kRx64TableSize> rx64_default_memory(uint8_t id, uint8_t firmware) {
    std::array<uint8_t, kRx64TableSize> m{};
    for (const auto& r : kTable) {
        if (!r.default_value) continue;
        const int v = *r.default_value;
        m[r.address] = static_cast<uint8_t>(v & 0xFF);
        if (r.size == 2) m[r.address + 1] = static_cast<uint8_t>(v >> 8);
    }
    m[addr::firmware_version] = firmware;
    m[addr::id] = id;
    return m;
}

}  // namespace arm::dxl
