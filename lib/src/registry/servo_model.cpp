#include "arm/registry/servo_model.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>

#include "arm/records/tokens.hpp"

namespace arm::registry {

namespace {

std::string where(const std::string& origin, const toml::node& node) {
    const auto& src = node.source();
    return src.begin.line ? fmt::format("{}: line {}", origin, src.begin.line) : origin;
}

template <class T>
T required(const toml::table& table, std::string_view key, const std::string& context) {
    const auto* node = table.get(key);
    if (!node) throw RegistryError(fmt::format("{}: missing '{}'", context, key));
    if constexpr (std::is_same_v<T, std::string>) {
        if (const auto v = node->value<std::string>()) return *v;
        throw RegistryError(fmt::format("{}: '{}' must be a string", context, key));
    } else if constexpr (std::is_same_v<T, double>) {
        if (const auto v = node->value<double>()) return *v;
        throw RegistryError(fmt::format("{}: '{}' must be a number", context, key));
    } else {
        if (const auto v = node->value<int64_t>()) return *v;
        throw RegistryError(fmt::format("{}: '{}' must be an integer", context, key));
    }
}

Access access_of(const std::string& text, const std::string& context) {
    if (text == "R") return Access::read_only;
    if (text == "RW") return Access::read_write;
    throw RegistryError(fmt::format("{}: access '{}' is neither R nor RW", context, text));
}

Area area_of(const std::string& text, const std::string& context) {
    if (text == "eeprom") return Area::eeprom;
    if (text == "ram") return Area::ram;
    throw RegistryError(fmt::format("{}: area '{}' is neither eeprom nor ram", context, text));
}

Encoding encoding_of(const toml::table& entry, const std::string& context) {
    const auto text = entry["encoding"].value_or(std::string("unsigned"));
    if (text == "unsigned") return Encoding::unsigned_int;
    if (text == "signed") return Encoding::signed_int;
    if (text == "sign_bit10") return Encoding::sign_bit10;
    if (text == "offset_2048") return Encoding::offset_2048;
    throw RegistryError(fmt::format("{}: unknown encoding '{}'", context, text));
}

EepromLock eeprom_lock_of(const std::string& text, const std::string& context) {
    if (text == "torque_enable") return EepromLock::torque_enable;
    if (text == "lock") return EepromLock::lock;
    throw RegistryError(fmt::format("{}: eeprom_lock '{}' is neither torque_enable nor lock", context, text));
}

// The range of values `size` bytes can hold: two's complement for a signed register, the raw
// bits for every other encoding (ranges of sign_bit10 and offset_2048 registers are raw values).
std::pair<int64_t, int64_t> representable(uint8_t size, Encoding encoding) {
    const int bits = 8 * size;
    if (encoding == Encoding::signed_int) return {-(int64_t{1} << (bits - 1)), (int64_t{1} << (bits - 1)) - 1};
    return {0, (int64_t{1} << bits) - 1};
}

Register parse_register(const toml::table& entry, const std::string& origin,
                        std::span<const Unit> units) {
    Register r;
    const std::string at = where(origin, entry);
    r.name = required<std::string>(entry, "name", at);
    const std::string context = fmt::format("{}: register {}", at, r.name);
    const int64_t address = required<int64_t>(entry, "address", context);
    const int64_t size = required<int64_t>(entry, "size", context);
    if (address < 0 || address > 0xFFFF) throw RegistryError(fmt::format("{}: address {} is outside 0..65535", context, address));
    if (size != 1 && size != 2 && size != 4 && size != 6)
        throw RegistryError(fmt::format("{}: size {} is not 1, 2, 4 or 6 bytes", context, size));
    r.address = static_cast<uint16_t>(address);
    r.size = static_cast<uint8_t>(size);
    r.access = access_of(required<std::string>(entry, "access", context), context);
    r.area = area_of(required<std::string>(entry, "area", context), context);
    r.min = required<int64_t>(entry, "min", context);
    r.max = required<int64_t>(entry, "max", context);
    if (const auto d = entry["default"].value<int64_t>()) r.default_value = *d;
    r.encoding = encoding_of(entry, context);
    r.unit = required<std::string>(entry, "unit", context);
    r.description = entry["description"].value_or(std::string());
    if (std::none_of(units.begin(), units.end(), [&](const Unit& u) { return u.name == r.unit; }))
        throw RegistryError(fmt::format("{}: unknown unit '{}'", context, r.unit));
    // Six-byte registers (a few model-information fields) are read as bytes, never as numbers.
    if (r.size <= 4) {
        const auto [lo, hi] = representable(r.size, r.encoding);
        if (r.min > r.max || r.min < lo || r.max > hi)
            throw RegistryError(fmt::format("{}: range {}..{} does not fit {} bytes", context, r.min, r.max, size));
        if (r.default_value && (*r.default_value < r.min || *r.default_value > r.max))
            throw RegistryError(fmt::format("{}: default {} is outside {}..{}", context, *r.default_value, r.min, r.max));
    }
    return r;
}

void check_no_overlap(const std::vector<Register>& registers, const std::string& origin) {
    for (size_t i = 1; i < registers.size(); ++i) {
        const Register& prev = registers[i - 1];
        if (registers[i].address < prev.address + prev.size)
            throw RegistryError(fmt::format("{}: register {} at {} overlaps {} ({} bytes at {})", origin,
                                            registers[i].name, registers[i].address, prev.name,
                                            prev.size, prev.address));
    }
}

toml::table parse_toml(std::string_view text, const std::string& origin) {
    try {
        return toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
        throw RegistryError(fmt::format("{}: line {}: {}", origin, e.source().begin.line, e.description()));
    }
}

}  // namespace

const Register* ServoModel::find(std::string_view wanted) const {
    for (const auto& r : registers)
        if (records::same_name(wanted, r.name)) return &r;
    return nullptr;
}

const Register* ServoModel::at(uint16_t address) const {
    for (const auto& r : registers)
        if (r.address == address) return &r;
    return nullptr;
}

const Register* ServoModel::covering(uint16_t address) const {
    for (const auto& r : registers)
        if (address >= r.address && address < r.address + r.size) return &r;
    return nullptr;
}

uint16_t ServoModel::table_size() const {
    return registers.empty() ? 0 : static_cast<uint16_t>(registers.back().address + registers.back().size);
}

std::vector<Unit> parse_units_toml(std::string_view text, const std::string& origin) {
    const toml::table doc = parse_toml(text, origin);
    std::vector<Unit> units;
    for (const auto& [key, node] : doc) {
        const auto* t = node.as_table();
        const std::string name(key.str());
        if (!t) throw RegistryError(fmt::format("{}: unit '{}' must be a table", origin, name));
        Unit u;
        u.name = name;
        u.symbol = (*t)["symbol"].value_or(std::string());
        if (const auto f = (*t)["factor"].value<double>()) u.fixed_factor = *f;
        u.conversion_key = (*t)["conversion"].value_or(std::string());
        if (u.fixed_factor && !u.conversion_key.empty())
            throw RegistryError(fmt::format("{}: unit '{}' has both a fixed factor and a conversion", origin, name));
        units.push_back(std::move(u));
    }
    return units;
}

ServoModel parse_servo_toml(std::string_view text, const std::string& origin,
                            std::span<const Unit> units) {
    const toml::table doc = parse_toml(text, origin);
    ServoModel m;
    m.name = required<std::string>(doc, "name", origin);
    const int64_t number = required<int64_t>(doc, "model_number", origin);
    if (number < 0 || number > 0xFFFF) throw RegistryError(fmt::format("{}: model_number {} is outside 0..65535", origin, number));
    m.model_number = static_cast<uint16_t>(number);
    m.protocol = static_cast<int>(required<int64_t>(doc, "protocol", origin));
    if (m.protocol != 1 && m.protocol != 2) throw RegistryError(fmt::format("{}: protocol {} is neither 1 nor 2", origin, m.protocol));
    m.source = required<std::string>(doc, "source", origin);
    m.eeprom_lock = eeprom_lock_of(required<std::string>(doc, "eeprom_lock", origin), origin);
    if (const auto* conv = doc["conversion"].as_table())
        for (const auto& [key, node] : *conv)
            if (const auto v = node.value<double>()) m.conversion.emplace(std::string(key.str()), *v);
    const auto* regs = doc["registers"].as_array();
    if (!regs || regs->empty()) throw RegistryError(fmt::format("{}: no registers", origin));
    for (const auto& node : *regs) {
        const auto* entry = node.as_table();
        if (!entry) throw RegistryError(fmt::format("{}: a register entry must be a table", where(origin, node)));
        m.registers.push_back(parse_register(*entry, origin, units));
    }
    std::sort(m.registers.begin(), m.registers.end(),
              [](const Register& a, const Register& b) { return a.address < b.address; });
    check_no_overlap(m.registers, origin);
    for (const auto& r : m.registers) {
        const auto unit = std::find_if(units.begin(), units.end(), [&](const Unit& u) { return u.name == r.unit; });
        if (!unit->conversion_key.empty() && !m.conversion.count(unit->conversion_key))
            throw RegistryError(fmt::format("{}: register {} is in {} but the model has no conversion.{}",
                                            origin, r.name, r.unit, unit->conversion_key));
    }
    return m;
}

std::optional<int64_t> decode_value(const Register& reg, std::span<const uint8_t> bytes) {
    if (bytes.size() != reg.size || reg.size > 4) return std::nullopt;
    uint64_t raw = 0;
    for (size_t i = 0; i < bytes.size(); ++i) raw |= static_cast<uint64_t>(bytes[i]) << (8 * i);
    if (reg.encoding != Encoding::signed_int) return static_cast<int64_t>(raw);
    const uint64_t sign = uint64_t{1} << (8 * reg.size - 1);
    return static_cast<int64_t>(raw ^ sign) - static_cast<int64_t>(sign);
}

int64_t signed_number(const Register& reg, int64_t value) {
    switch (reg.encoding) {
        case Encoding::sign_bit10: return (value & 0x400) ? -(value & 0x3FF) : (value & 0x3FF);
        case Encoding::offset_2048: return value - 2048;
        case Encoding::signed_int:
        case Encoding::unsigned_int: break;
    }
    return value;
}

std::optional<std::vector<uint8_t>> encode_value(const Register& reg, int64_t value) {
    if (value < reg.min || value > reg.max || reg.size > 4) return std::nullopt;
    const auto raw = static_cast<uint64_t>(value);  // two's complement for a negative value
    std::vector<uint8_t> out(reg.size);
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<uint8_t>(raw >> (8 * i));
    return out;
}

}  // namespace arm::registry
