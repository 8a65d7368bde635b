#include "arm/sim/servo_lookup.hpp"

namespace arm::sim {

ServoOnBus servo_on_bus(Bus& bus, int id) {
    for (size_t i = 0; i < bus.device_count(); ++i) {
        Device& d = bus.device(i);
        const std::vector<int> ids = d.ids();
        if (ids.size() != 1 || ids[0] != id) continue;
        if (auto* s = dynamic_cast<Dxl1Servo*>(&d)) return {s, nullptr, &s->model()};
        if (auto* s = dynamic_cast<Dxl2Servo*>(&d)) return {nullptr, s, &s->model()};
    }
    return {};
}

}  // namespace arm::sim
