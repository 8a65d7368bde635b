#include "arm/protocol/control_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <vector>

#include "arm/records/tokens.hpp"
#include "arm/registry/registry.hpp"

namespace arm::dxl {

namespace {

// How a registry register's value reads for people: its unit and encoding in the registry file,
// and the Protocol 1.0 baud_rate register's divisor of units::baud_clock (a formula, not a factor
// the registry's units could hold). Moving speed is a command, read as the joint-mode speed; the
// present speed is a reading, with its direction bit.
Unit unit_of(const registry::Register& r) {
    const bool sign_bit = r.encoding == registry::Encoding::sign_bit10;
    if (r.name == "baud_rate") return Unit::baud;
    if (r.unit == "position") return Unit::position;
    if (r.unit == "velocity") return r.writable() ? Unit::speed_rpm : Unit::signed_speed;
    if (r.unit == "load") return sign_bit ? Unit::signed_load : Unit::torque;
    if (r.unit == "voltage") return Unit::voltage;
    if (r.unit == "temperature") return Unit::celsius;
    if (r.unit == "time_2us") return Unit::delay_us;
    return Unit::none;
}

// What the request guard makes of a write (armkit's policy, not a servo fact, so it stays here):
// the registers whose values the joint limits and the tandem pairs constrain, and the two that
// decide how the servo is reached.
Safety safety_of(std::string_view name) {
    for (std::string_view n : {"cw_angle_limit", "ccw_angle_limit", "max_torque", "goal_position",
                               "moving_speed", "torque_limit"})
        if (name == n) return Safety::limited;
    if (name == "id" || name == "baud_rate") return Safety::addressing;
    return Safety::none;
}

Register from_registry(const registry::Register& r) {
    Register out;
    out.address = static_cast<uint8_t>(r.address);
    out.size = r.size;
    out.name = r.name;  // the registry's models live as long as the program
    out.access = r.writable() ? Access::read_write : Access::read_only;
    out.area = r.area == registry::Area::eeprom ? Area::eeprom : Area::ram;
    out.min = static_cast<int>(r.min);
    out.max = static_cast<int>(r.max);
    out.unit = unit_of(r);
    if (r.default_value) out.default_value = static_cast<int>(*r.default_value);
    out.description = r.description;
    out.safety = safety_of(r.name);
    return out;
}

// The RX-64's registers as data/servos/RX-64.toml holds them (ROBOTIS e-manual, RX-64: address,
// size, access and initial value as tabled there, ranges from the register descriptions), read
// once through the registry. The file is part of the build and checked by tests/unit/registry,
// so it is always there.
const std::vector<Register>& table() {
    static const std::vector<Register> rows = [] {
        std::vector<Register> out;
        for (const registry::Register& r : registry::find_servo("RX-64")->registers)
            out.push_back(from_registry(r));
        return out;
    }();
    return rows;
}

}  // namespace

std::span<const Register> rx64_control_table() { return table(); }

const Register* find_register(std::string_view name) {
    for (const auto& r : table())
        if (records::same_name(name, r.name)) return &r;
    return nullptr;
}

const Register* register_at(uint8_t address) {
    // A table by address: the decoder looks up every register field of every packet.
    static const std::array<const Register*, 256> by_address = [] {
        std::array<const Register*, 256> t{};
        for (const auto& r : table()) t[r.address] = &r;
        return t;
    }();
    return by_address[address];
}

const Register* register_covering(uint8_t address) {
    for (const auto& r : table())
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
    for (const auto& r : table()) {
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
