#include "arm/monitor/watcher.hpp"

#include <algorithm>

#include "arm/registry/registry.hpp"
#include "arm/transport/scan.hpp"

namespace arm::monitor {

Watcher::Watcher(Transport& transport, const std::vector<setup::Servo>& servos, const setup::LinkOptions& link)
    : transport_(transport) {
    std::vector<setup::Servo> sorted = servos;
    std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    for (const setup::Servo& s : sorted) {
        if (!s.model) continue;
        sessions_.push_back(std::make_unique<setup::Session>(transport, s, link));
        plans_.push_back(plan_watch(*s.model, s.id));
    }
}

std::vector<Sample> Watcher::poll_all(Nanos t) {
    std::vector<Sample> samples;
    const Nanos first = transport_.now();
    for (size_t i = 0; i < sessions_.size(); ++i) {
        const Nanos sent = transport_.now() - first;
        Sample s = poll_servo(sessions_[i]->master(), plans_[i]);
        s.t = t + sent;
        samples.push_back(std::move(s));
        if (samples.back().state == SampleState::port_failed) break;
    }
    return samples;
}

std::vector<setup::Servo> servos_of(const std::vector<scan::Found>& found) {
    std::vector<setup::Servo> servos;
    for (const scan::Found& f : found) {
        const registry::ServoModel* model = f.model.empty() ? nullptr : registry::find_servo(f.model);
        if (!model) continue;
        servos.push_back({f.id, f.protocol, f.baud, f.model_number, f.firmware, model});
    }
    return servos;
}

}  // namespace arm::monitor
