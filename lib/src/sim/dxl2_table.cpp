// The control table of a simulated Protocol 2.0 servo (dxl2_table.hpp).
#include "sim/dxl2_table.hpp"

#include <algorithm>
#include <string>

namespace arm::sim::dxl2sim {
namespace {

using registry::Register;
constexpr uint8_t err(dxl2::ErrorNumber e) { return static_cast<uint8_t>(e); }

// "indirect_data_17" -> "indirect_address_17": the e-manual pairs them by number
// (_includes/en/dxl/control_table_indirect_data.md).
std::string indirect_address_name(std::string_view data_name) {
    constexpr std::string_view kData = "indirect_data_";
    if (!data_name.starts_with(kData)) return {};
    return "indirect_address_" + std::string(data_name.substr(kData.size()));
}

void store(std::vector<uint8_t>& image, const Register& reg, int64_t value) {
    for (int i = 0; i < reg.size; ++i)
        image[reg.address + i] = static_cast<uint8_t>(static_cast<uint64_t>(value) >> (8 * i));
}

// What a reset leaves a register at: its initial value, else 0 for a writable one. A read-only
// register without an initial value (Present Temperature, Present Input Voltage, Firmware
// Version) is what the servo measures or is, which no reset changes.
void reset_register(std::vector<uint8_t>& image, const Register& r) {
    if (r.default_value) store(image, r, *r.default_value);
    else if (r.writable()) store(image, r, 0);
}

}  // namespace

ControlTable::ControlTable(const registry::ServoModel& model)
    : model_(&model), memory_(model.table_size(), 0), indirect_of_(model.table_size(), 0) {
    for (const Register& r : model.registers) {
        const std::string pair = indirect_address_name(r.name);
        if (pair.empty()) continue;
        if (const Register* a = model.find(pair)) indirect_of_[r.address] = a->address;
    }
    reset_to_defaults();
}

void ControlTable::reset_to_defaults(ResetKeeps keeps) {
    const int64_t id = get("id"), baud = get("baud_rate");
    for (const Register& r : model_->registers) reset_register(memory_, r);
    if (keeps != ResetKeeps::nothing) set("id", id);
    if (keeps == ResetKeeps::id_and_baud) set("baud_rate", baud);
}

void ControlTable::reset_ram() {
    for (const Register& r : model_->registers)
        if (r.area == registry::Area::ram) reset_register(memory_, r);
}

int64_t ControlTable::value_in(const Register& reg, const std::vector<uint8_t>& image) const {
    return registry::decode_value(reg, std::span(image).subspan(reg.address, reg.size)).value_or(0);
}

int64_t ControlTable::get(std::string_view name) const {
    const Register* r = model_->find(name);
    return r ? value_in(*r, memory_) : 0;
}

void ControlTable::set(std::string_view name, int64_t value) {
    if (const Register* r = model_->find(name)) store(memory_, *r, value);
}

uint16_t ControlTable::target_of(uint16_t address) const {
    const uint16_t pointer = address < indirect_of_.size() ? indirect_of_[address] : 0;
    if (pointer == 0) return address;
    return static_cast<uint16_t>(memory_[pointer] | (memory_[pointer + 1] << 8));
}

std::optional<std::vector<uint8_t>> ControlTable::read(uint16_t address, uint16_t length) const {
    if (length == 0 || size_t(address) + length > memory_.size()) return std::nullopt;
    std::vector<uint8_t> out;
    out.reserve(length);
    for (uint16_t a = address; a < address + length; ++a) {
        const uint16_t t = target_of(a);
        out.push_back(t < memory_.size() ? memory_[t] : 0);
    }
    return out;
}

std::vector<std::pair<uint16_t, uint8_t>> ControlTable::targets(uint16_t address,
                                                                std::span<const uint8_t> data) const {
    std::vector<std::pair<uint16_t, uint8_t>> out;
    for (size_t i = 0; i < data.size(); ++i) out.emplace_back(target_of(uint16_t(address + i)), data[i]);
    return out;
}

std::vector<std::string_view> ControlTable::touched(uint16_t address, size_t size) const {
    std::vector<std::string_view> names;
    for (size_t i = 0; i < size; ++i) {
        const Register* r = model_->covering(target_of(uint16_t(address + i)));
        if (r && std::find(names.begin(), names.end(), r->name) == names.end()) names.push_back(r->name);
    }
    return names;
}

uint8_t ControlTable::check_register(const Register& reg, const std::vector<uint8_t>& image,
                                     bool position_limits) const {
    const int64_t v = value_in(reg, image);
    if (v < reg.min || v > reg.max) return err(dxl2::ErrorNumber::data_range);
    // Operating Mode takes only the modes the model's page lists (2 is none of them).
    const bool mode = reg.name == "operating_mode" && !model_->operating_modes.empty();
    if (mode && !model_->mode(static_cast<int>(v))) return err(dxl2::ErrorNumber::data_range);
    // A limit is read from the image being written, so that one write may set a limit and a
    // goal within it together.
    if (const Register* l = reg.limit.empty() ? nullptr : model_->find(reg.limit)) {
        const int64_t bound = value_in(*l, image);
        if (v < -bound || v > bound) return err(dxl2::ErrorNumber::data_limit);
    }
    const Register* lo = reg.limit_min.empty() ? nullptr : model_->find(reg.limit_min);
    const Register* hi = reg.limit_max.empty() ? nullptr : model_->find(reg.limit_max);
    if (position_limits && lo && hi && (v < value_in(*lo, image) || v > value_in(*hi, image)))
        return err(dxl2::ErrorNumber::data_limit);
    return 0;
}

uint8_t ControlTable::check_write(uint16_t address, std::span<const uint8_t> data, bool position_limits) const {
    if (data.empty()) return err(dxl2::ErrorNumber::data_length);
    if (size_t(address) + data.size() > memory_.size()) return err(dxl2::ErrorNumber::access);
    std::vector<uint8_t> image = memory_;
    std::vector<const Register*> regs;
    std::vector<bool> written(memory_.size(), false);
    for (const auto& [t, byte] : targets(address, data)) {
        const Register* r = t < memory_.size() ? model_->covering(t) : nullptr;
        if (!r || !r->writable()) return err(dxl2::ErrorNumber::access);
        const bool locked = model_->eeprom_lock == registry::EepromLock::torque_enable &&
                            r->area == registry::Area::eeprom && get("torque_enable") != 0;
        if (locked) return err(dxl2::ErrorNumber::access);
        image[t] = byte;
        written[t] = true;
        if (std::find(regs.begin(), regs.end(), r) == regs.end()) regs.push_back(r);
    }
    for (const Register* r : regs) {
        // Every byte of a register, or the data length error (writing 2 bytes of a 4-byte one).
        for (int i = 0; i < r->size; ++i)
            if (!written[r->address + i]) return err(dxl2::ErrorNumber::data_length);
        if (const uint8_t e = check_register(*r, image, position_limits)) return e;
    }
    return 0;
}

uint8_t ControlTable::write(uint16_t address, std::span<const uint8_t> data, bool position_limits) {
    if (const uint8_t e = check_write(address, data, position_limits)) return e;
    for (const auto& [t, byte] : targets(address, data)) memory_[t] = byte;
    return 0;
}

void ControlTable::restore_eeprom(const std::vector<uint8_t>& saved) {
    for (const Register& r : model_->registers)
        if (r.area == registry::Area::eeprom && r.writable())
            std::copy_n(saved.begin() + r.address, r.size, memory_.begin() + r.address);
}

}  // namespace arm::sim::dxl2sim
