#include "arm/registry/register_index.hpp"

#include "arm/registry/registry.hpp"

namespace arm::registry {

RegisterIndex::RegisterIndex(const ServoModel& model) : model_(&model) {
    for (const Register& r : model.registers) {
        // ServoModel::at answers the first register at an address; registers never overlap
        // (the registry checks), so each address has at most one.
        if (r.address >= entries_.size()) entries_.resize(size_t(r.address) + 1);
        Entry& e = entries_[r.address];
        if (e.reg) continue;
        e.reg = &r;
        e.unit = find_unit(r.unit);
        e.factor = unit_factor(model, r);
    }
}

}  // namespace arm::registry
