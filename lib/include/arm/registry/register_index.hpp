// A servo model's registers by address, each with its unit and factor looked up once: what a
// decoder needs for every byte of a packet's data (arm-packet-decode words millions of
// registers a second), where ServoModel::at searches the table and physical_value looks the
// unit up by name on every call. Built from the model (its registers and units stay the one
// source) and valid as long as the model is.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "arm/registry/servo_model.hpp"

namespace arm::registry {

class RegisterIndex {
public:
    struct Entry {
        const Register* reg = nullptr;
        const Unit* unit = nullptr;   //!< find_unit(reg->unit), nullptr when unknown
        std::optional<double> factor; //!< unit_factor(model, *reg)
        //! physical_value(model, *reg, value), with the same arithmetic.
        std::optional<double> physical(int64_t value) const {
            if (!factor) return std::nullopt;
            return static_cast<double>(signed_number(*reg, value)) * *factor;
        }
    };

    explicit RegisterIndex(const ServoModel& model);
    const ServoModel& model() const { return *model_; }
    //! The register starting at `address` (ServoModel::at), or nullptr.
    const Entry* at(uint32_t address) const {
        return address < entries_.size() && entries_[address].reg ? &entries_[address] : nullptr;
    }

private:
    const ServoModel* model_;
    std::vector<Entry> entries_;  //!< by address, up to the table's size
};

}  // namespace arm::registry
