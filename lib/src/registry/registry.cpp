#include "arm/registry/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <mutex>

#include "registry/embedded_files.hpp"

namespace arm::registry {

namespace {

// "MX-28(2.0)" and the file stem "MX-28-2.0" name one model; case does not matter.
std::string canonical_name(std::string_view name) {
    std::string out;
    for (char c : name) {
        if (c == '(') {
            out += '-';
            continue;
        }
        if (c == ')') continue;
        out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    return out;
}

// Each model file is parsed the first time it is asked for, not all of them at the first
// lookup: a tool that needs the RX-64 parses one file of the eighteen. A model once parsed stays
// where it is (the pointers find_servo returns live as long as the program).
class LazyModels {
public:
    // The model of file `index`, parsed now if it has not been. The files are part of the build:
    // one that does not parse is a build defect, caught by tests/unit/registry (every file
    // parsed), so an exception here never reaches a user.
    const ServoModel& get(size_t index) {
        std::lock_guard<std::mutex> lock(mutex_);
        std::unique_ptr<ServoModel>& slot = parsed_[index];
        if (!slot) {
            const embedded::File& f = embedded::kServoFiles[index];
            slot = std::make_unique<ServoModel>(parse_servo_toml(f.text, f.name, units()));
        }
        return *slot;
    }

    size_t count() {
        std::lock_guard<std::mutex> lock(mutex_);
        return static_cast<size_t>(std::count_if(parsed_.begin(), parsed_.end(), [](const auto& p) { return p != nullptr; }));
    }

private:
    std::mutex mutex_;
    std::vector<std::unique_ptr<ServoModel>> parsed_ =
        std::vector<std::unique_ptr<ServoModel>>(embedded::kServoFileCount);
};

LazyModels& lazy_models() {
    static LazyModels models;
    return models;
}

// The file holding model `canonical` ("MX-28-2.0"): its stem is the model's name with "(2.0)"
// spelt "-2.0" (tests/servos/check_registry.py holds every file to that), or kServoFileCount.
size_t file_of(const std::string& canonical) {
    for (size_t i = 0; i < embedded::kServoFileCount; ++i) {
        std::string_view stem = embedded::kServoFiles[i].name;
        stem = stem.substr(0, stem.rfind('.'));
        if (canonical_name(stem) == canonical) return i;
    }
    return embedded::kServoFileCount;
}

}  // namespace

const std::vector<Unit>& units() {
    static const std::vector<Unit> all =
        parse_units_toml(embedded::kUnitsFile.text, embedded::kUnitsFile.name);
    return all;
}

const std::vector<ServoModel>& servo_models() {
    static const std::vector<ServoModel> all = [] {
        std::vector<ServoModel> models;
        for (size_t i = 0; i < embedded::kServoFileCount; ++i) models.push_back(lazy_models().get(i));
        return models;
    }();
    return all;
}

const ServoModel* find_servo(std::string_view name) {
    const std::string wanted = canonical_name(name);
    const size_t i = file_of(wanted);
    if (i == embedded::kServoFileCount) return nullptr;
    const ServoModel& m = lazy_models().get(i);
    return canonical_name(m.name) == wanted ? &m : nullptr;
}

size_t parsed_model_count() { return lazy_models().count(); }

const ServoModel* servo_by_number(uint16_t number) {
    for (size_t i = 0; i < embedded::kServoFileCount; ++i)
        if (const ServoModel& m = lazy_models().get(i); m.model_number == number) return &m;
    return nullptr;
}

const Unit* find_unit(std::string_view name) {
    for (const auto& u : units())
        if (u.name == name) return &u;
    return nullptr;
}

std::optional<double> unit_factor(const ServoModel& model, const Register& reg) {
    const Unit* unit = find_unit(reg.unit);
    if (!unit) return std::nullopt;
    if (unit->fixed_factor) return *unit->fixed_factor;
    if (unit->conversion_key.empty()) return std::nullopt;
    const auto it = model.conversion.find(unit->conversion_key);
    if (it == model.conversion.end()) return std::nullopt;
    return it->second;
}

std::optional<double> physical_value(const ServoModel& model, const Register& reg, int64_t value) {
    const auto factor = unit_factor(model, reg);
    if (!factor) return std::nullopt;
    return static_cast<double>(signed_number(reg, value)) * *factor;
}

std::optional<double> return_delay_us(const ServoModel& model, int64_t value) {
    const Register* reg = model.find("return_delay_time");
    return reg ? physical_value(model, *reg, value) : std::nullopt;
}

double longest_return_delay_us() {
    static const double longest = [] {
        double us = 0;
        for (const auto& m : servo_models())
            if (const Register* reg = m.find("return_delay_time"))
                us = std::max(us, return_delay_us(m, reg->max).value_or(0));
        return us;
    }();
    return longest;
}

std::string servo_names() {
    std::string out;
    for (const auto& m : servo_models()) {
        if (!out.empty()) out += ", ";
        out += m.name;
    }
    return out;
}

}  // namespace arm::registry
