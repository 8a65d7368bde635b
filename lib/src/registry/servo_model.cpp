#include "arm/registry/servo_model.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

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

// An optional string key: "" when absent, an error when it is there but no string.
std::string optional_string(const toml::table& table, std::string_view key, const std::string& context) {
    const auto* node = table.get(key);
    if (!node) return {};
    if (const auto v = node->value<std::string>()) return *v;
    throw RegistryError(fmt::format("{}: '{}' must be a string", context, key));
}

// flags = { BIT = "name", ... }: bits the register holds, names in snake_case, each once.
std::map<int, std::string> parse_flags(const toml::table& entry, const std::string& context, int size) {
    std::map<int, std::string> flags;
    const auto* node = entry.get("flags");
    if (!node) return flags;
    const auto* t = node->as_table();
    if (!t) throw RegistryError(fmt::format("{}: 'flags' must be a table of BIT = \"name\"", context));
    for (const auto& [key, value] : *t) {
        const std::string k(key.str());
        char* end = nullptr;
        const long bit = std::strtol(k.c_str(), &end, 10);
        const auto name = value.value<std::string>();
        if (k.empty() || *end != '\0' || bit < 0 || bit >= 8 * size)
            throw RegistryError(fmt::format("{}: flags.{}: not a bit of a {}-byte register", context, k, size));
        if (!name || name->empty() || !std::all_of(name->begin(), name->end(), [](char c) {
                return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
            }))
            throw RegistryError(fmt::format("{}: flags.{}: the name must be snake_case text", context, k));
        for (const auto& [other, other_name] : flags)
            if (other_name == *name)
                throw RegistryError(fmt::format("{}: flags: '{}' names bits {} and {}", context, *name, other, bit));
        flags.emplace(static_cast<int>(bit), *name);
    }
    return flags;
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
    r.limit = optional_string(entry, "limit", context);
    r.limit_min = optional_string(entry, "limit_min", context);
    r.limit_max = optional_string(entry, "limit_max", context);
    if (r.limit_min.empty() != r.limit_max.empty())
        throw RegistryError(fmt::format("{}: 'limit_min' and 'limit_max' go together (one bounds each end)", context));
    if (!r.limit.empty() && !r.limit_min.empty())
        throw RegistryError(fmt::format("{}: 'limit' (+-one register) and 'limit_min'/'limit_max' exclude each other", context));
    r.flags = parse_flags(entry, context, r.size);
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

// A limit key names another register of the same model (the one whose value bounds this one).
// (By its exact name: a file spells names one way, find()'s looser spellings are for users.)
bool has_register(const ServoModel& m, const std::string& name) {
    return std::any_of(m.registers.begin(), m.registers.end(), [&](const Register& r) { return r.name == name; });
}

void check_limits(const ServoModel& m, const std::string& origin) {
    for (const auto& r : m.registers) {
        const std::pair<const char*, const std::string*> keys[] = {
            {"limit", &r.limit}, {"limit_min", &r.limit_min}, {"limit_max", &r.limit_max}};
        for (const auto& [key, target] : keys)
            if (!target->empty() && (*target == r.name || !has_register(m, *target)))
                throw RegistryError(fmt::format("{}: register {}: '{}' names '{}', which is not another register of the model",
                                                origin, r.name, key, *target));
    }
}

// baud_rates = { VALUE = BPS, ... }: every key a value the baud_rate register holds, every rate
// positive; baud_clock, where there is one, positive too.
void parse_bauds(const toml::table& doc, ServoModel& m, const std::string& origin) {
    if (const auto* clock = doc.get("baud_clock")) {
        const auto v = clock->value<int64_t>();
        if (!v || *v <= 0 || *v > std::numeric_limits<int>::max())
            throw RegistryError(fmt::format("{}: 'baud_clock' must be a positive integer [bit/s]", where(origin, *clock)));
        m.baud_clock = static_cast<int>(*v);
    }
    const auto* node = doc.get("baud_rates");
    if (!node) return;
    const auto* table = node->as_table();
    if (!table) throw RegistryError(fmt::format("{}: 'baud_rates' must be a table of value = bit/s", where(origin, *node)));
    const Register* reg = m.find("baud_rate");
    for (const auto& [key, rate] : *table) {
        const std::string k(key.str());
        char* end = nullptr;
        const long long value = std::strtoll(k.c_str(), &end, 10);
        const std::string context = fmt::format("{}: baud_rates.{}", where(origin, rate), k);
        if (k.empty() || *end != '\0') throw RegistryError(fmt::format("{}: the key is not a baud_rate value (an integer)", context));
        if (reg && (value < reg->min || value > reg->max))
            throw RegistryError(fmt::format("{}: value {} is outside baud_rate's range {}..{}", context, value, reg->min, reg->max));
        const auto bps = rate.value<int64_t>();
        if (!bps || *bps <= 0 || *bps > std::numeric_limits<int>::max())
            throw RegistryError(fmt::format("{}: the rate must be a positive integer [bit/s]", context));
        m.baud_rates.emplace(value, static_cast<int>(*bps));
    }
}

// operating_modes = [ { value, name, goal, position_limits }, ... ]: values the operating_mode
// register holds, each once, names from the fixed list, goals registers of the model.
void parse_modes(const toml::table& doc, ServoModel& m, const std::string& origin) {
    const auto* node = doc.get("operating_modes");
    if (!node) return;
    const auto* modes = node->as_array();
    if (!modes) throw RegistryError(fmt::format("{}: 'operating_modes' must be an array of tables", where(origin, *node)));
    const Register* reg = m.find("operating_mode");
    if (!reg) throw RegistryError(fmt::format("{}: 'operating_modes' but no register operating_mode", where(origin, *node)));
    static constexpr std::string_view kNames[] = {"current", "velocity", "position", "extended_position",
                                                  "current_based_position", "pwm"};
    for (const auto& item : *modes) {
        const auto* entry = item.as_table();
        const std::string at = where(origin, item);
        if (!entry) throw RegistryError(fmt::format("{}: an operating_modes entry must be a table", at));
        OperatingMode mode;
        const int64_t value = required<int64_t>(*entry, "value", fmt::format("{}: operating mode", at));
        const std::string context = fmt::format("{}: operating mode {}", at, value);
        if (value < reg->min || value > reg->max)
            throw RegistryError(fmt::format("{}: value is outside operating_mode's range {}..{}", context, reg->min, reg->max));
        mode.value = static_cast<int>(value);
        mode.name = required<std::string>(*entry, "name", context);
        if (std::find(std::begin(kNames), std::end(kNames), mode.name) == std::end(kNames))
            throw RegistryError(fmt::format("{}: unknown mode name '{}'", context, mode.name));
        mode.goal = required<std::string>(*entry, "goal", context);
        if (!has_register(m, mode.goal))
            throw RegistryError(fmt::format("{}: goal '{}' is not a register of the model", context, mode.goal));
        if (const auto* pl = entry->get("position_limits")) {
            const auto b = pl->value<bool>();
            if (!b) throw RegistryError(fmt::format("{}: 'position_limits' must be true or false", context));
            mode.position_limits = *b;
        }
        if (m.mode(mode.value)) throw RegistryError(fmt::format("{}: listed twice", context));
        m.operating_modes.push_back(std::move(mode));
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

namespace {
// The margin is taken of the servo's own rate, as sim/bus.cpp does.
bool within_margin(int bps, int servo_bps) {
    return double(std::llabs(int64_t{bps} - servo_bps)) <= kBaudTolerance * servo_bps;
}
}  // namespace

std::optional<int> ServoModel::baud_of(int64_t value) const {
    if (const auto it = baud_rates.find(value); it != baud_rates.end()) return it->second;
    if (baud_clock <= 0 || value < 0) return std::nullopt;
    // The formula holds for what the register can hold, not for any number.
    if (const Register* reg = find("baud_rate"); reg && (value < reg->min || value > reg->max)) return std::nullopt;
    return static_cast<int>(baud_clock / (value + 1));
}

std::optional<int64_t> ServoModel::baud_value_for(int bps) const {
    if (bps <= 0) return std::nullopt;
    std::optional<int64_t> best;
    int64_t best_error = 0;
    const auto consider = [&](int64_t value) {
        const auto rate = baud_of(value);
        if (!rate || !within_margin(bps, *rate)) return;
        const int64_t error = std::llabs(int64_t{bps} - *rate);
        if (!best || error < best_error) best = value, best_error = error;
    };
    for (const auto& [value, rate] : baud_rates) consider(value);
    if (baud_clock > 0) {
        // baud_clock / (value + 1) is nearest bps around value = clock / bps - 1; a listed value
        // means its listed rate, not the formula's, and was considered above.
        const int64_t guess = std::llround(double(baud_clock) / bps) - 1;
        for (int64_t v = guess - 1; v <= guess + 1; ++v)
            if (!baud_rates.count(v)) consider(v);
    }
    return best;
}

const OperatingMode* ServoModel::mode(int value) const {
    for (const auto& m : operating_modes)
        if (m.value == value) return &m;
    return nullptr;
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

namespace {
// no_load_speed = { rpm = R, volts = V }: both positive.
void parse_no_load_speed(const toml::table& doc, ServoModel& m, const std::string& origin) {
    const auto* node = doc.get("no_load_speed");
    if (!node) return;
    const auto* t = node->as_table();
    const auto rpm = t ? (*t)["rpm"].value<double>() : std::nullopt;
    const auto volts = t ? (*t)["volts"].value<double>() : std::nullopt;
    if (!rpm || !volts || !(*rpm > 0) || !(*volts > 0) || t->size() != 2)
        throw RegistryError(fmt::format("{}: 'no_load_speed' must be {{ rpm = R, volts = V }}, both positive",
                                        where(origin, *node)));
    m.no_load_rpm = *rpm;
    m.no_load_volts = *volts;
}

// bulk_read = true | false: a Protocol 1.0 fact (every 2.0 firmware has BULK_READ).
void parse_bulk_read(const toml::table& doc, ServoModel& m, const std::string& origin) {
    const auto* node = doc.get("bulk_read");
    if (!node) return;
    const auto* v = node->as_boolean();
    if (!v) throw RegistryError(fmt::format("{}: 'bulk_read' must be true or false", where(origin, *node)));
    if (m.protocol != 1) throw RegistryError(fmt::format("{}: 'bulk_read' is for Protocol 1.0 models", where(origin, *node)));
    m.bulk_read = v->get();
}

// multi_turn = { angle_limits = L, goal_min = A, goal_max = B }: L a value both angle limits can
// hold, A..B within goal_position's range, and the registers the mode uses present.
void parse_multi_turn(const toml::table& doc, ServoModel& m, const std::string& origin) {
    const auto* node = doc.get("multi_turn");
    if (!node) return;
    const auto* t = node->as_table();
    const auto limits = t ? (*t)["angle_limits"].value<int64_t>() : std::nullopt;
    const auto lo = t ? (*t)["goal_min"].value<int64_t>() : std::nullopt;
    const auto hi = t ? (*t)["goal_max"].value<int64_t>() : std::nullopt;
    const std::string at = where(origin, *node);
    if (!limits || !lo || !hi || t->size() != 3)
        throw RegistryError(fmt::format("{}: 'multi_turn' must be {{ angle_limits = L, goal_min = A, goal_max = B }}", at));
    for (const char* name : {"cw_angle_limit", "ccw_angle_limit", "goal_position", "present_position",
                             "multi_turn_offset", "resolution_divider"})
        if (!has_register(m, name)) throw RegistryError(fmt::format("{}: 'multi_turn' but no register {}", at, name));
    for (const char* name : {"cw_angle_limit", "ccw_angle_limit"}) {
        const Register* r = m.find(name);
        if (*limits < r->min || *limits > r->max)
            throw RegistryError(fmt::format("{}: angle_limits {} is outside {}'s range {}..{}", at, *limits, name, r->min, r->max));
    }
    const Register* goal = m.find("goal_position");
    if (*lo > *hi || *lo < goal->min || *hi > goal->max)
        throw RegistryError(fmt::format("{}: goal_min..goal_max {}..{} is not within goal_position's range {}..{}", at,
                                        *lo, *hi, goal->min, goal->max));
    m.multi_turn = MultiTurn{*limits, *lo, *hi};
}

// joint_control_mode = V: the value of register control_mode that selects joint mode (XL-320).
void parse_joint_control_mode(const toml::table& doc, ServoModel& m, const std::string& origin) {
    const auto* node = doc.get("joint_control_mode");
    if (!node) return;
    const std::string at = where(origin, *node);
    const auto v = node->value<int64_t>();
    const Register* r = m.find("control_mode");
    if (!v) throw RegistryError(fmt::format("{}: 'joint_control_mode' must be an integer", at));
    if (!r) throw RegistryError(fmt::format("{}: 'joint_control_mode' but no register control_mode", at));
    if (*v < r->min || *v > r->max)
        throw RegistryError(fmt::format("{}: joint_control_mode {} is outside control_mode's range {}..{}", at, *v, r->min, r->max));
    m.joint_control_mode = *v;
}

}  // namespace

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
    check_limits(m, origin);
    parse_bauds(doc, m, origin);
    parse_modes(doc, m, origin);
    parse_no_load_speed(doc, m, origin);
    parse_bulk_read(doc, m, origin);
    parse_multi_turn(doc, m, origin);
    parse_joint_control_mode(doc, m, origin);
    for (const auto& r : m.registers) {
        const auto unit = std::find_if(units.begin(), units.end(), [&](const Unit& u) { return u.name == r.unit; });
        if (!unit->conversion_key.empty() && !m.conversion.count(unit->conversion_key))
            throw RegistryError(fmt::format("{}: register {} is in {} but the model has no conversion.{}",
                                            origin, r.name, r.unit, unit->conversion_key));
    }
    return m;
}

std::string flag_text(const Register& reg, int64_t value) {
    if (value == 0) return "none";
    std::string out;
    for (int bit = 0; bit < 64; ++bit) {
        if (!((static_cast<uint64_t>(value) >> bit) & 1)) continue;
        if (!out.empty()) out += '|';
        const auto it = reg.flags.find(bit);
        out += it != reg.flags.end() ? it->second : fmt::format("bit{}", bit);
    }
    return out;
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
