#include "arm/monitor/watch_plan.hpp"

#include <algorithm>

namespace arm::monitor {

namespace {

const registry::Register* register_of(const registry::ServoModel& model, const Quantity& q) {
    for (std::string_view name : q.registers)
        if (!name.empty())
            if (const registry::Register* r = model.find(name)) return r;
    return nullptr;
}

}  // namespace

WatchPlan plan_watch(const registry::ServoModel& model, int id) {
    WatchPlan plan;
    plan.id = id;
    plan.model = &model;
    int first = -1, end = -1;
    for (size_t i = 0; i < kQuantityCount; ++i) {
        const registry::Register* r = register_of(model, kQuantities[i]);
        plan.registers[i] = r;
        if (!r) continue;
        first = first < 0 ? r->address : std::min<int>(first, r->address);
        end = std::max<int>(end, r->address + r->size);
    }
    if (first >= 0) {
        plan.first_address = static_cast<std::uint16_t>(first);
        plan.length = static_cast<std::uint16_t>(end - first);
    }
    return plan;
}

}  // namespace arm::monitor
