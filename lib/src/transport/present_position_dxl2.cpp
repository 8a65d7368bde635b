#include "arm/transport/present_position.hpp"

#include <fmt/format.h>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"

namespace arm {

namespace {

// One register's value, read through a READ of it.
PositionReading read_register(BusMaster& master, int id, const registry::ServoModel& model, const char* name) {
    PositionReading p;
    const registry::Register* reg = model.find(name);
    if (!reg) {
        p.failure = fmt::format("no reading from id {}: the {} has no {} register", id, model.name, name);
        return p;
    }
    p.transaction = master.send(dxl2::read(static_cast<std::uint8_t>(id), reg->address, reg->size));
    if (p.transaction.status != TransactionStatus::ok) return p;
    const auto fail = [&](const std::string& why) {
        p.failure = fmt::format("no reading from id {}: {}", id, why);
        return p;
    };
    if (p.transaction.replies.empty()) return fail("it answers no READ (status return level 0)");
    const Reply& r = p.transaction.replies.front();
    p.device_error = r.error != 0;
    if (r.error) return fail(fmt::format("it replied with error {}", dxl2::error_text(r.error)));
    const std::optional<int64_t> v = registry::decode_value(*reg, r.data);
    if (!v) return fail(fmt::format("its status carries {} bytes, not {}", r.data.size(), reg->size));
    p.raw = *v;
    p.deg = registry::physical_value(model, *reg, registry::signed_number(*reg, *v)).value_or(0);
    return p;
}

}  // namespace

PositionReading read_present_position(BusMaster& master, int id, const registry::ServoModel& model) {
    return read_register(master, id, model, "present_position");
}

StillResult wait_until_still(BusMaster& master, std::span<const std::pair<int, const registry::ServoModel*>> servos,
                             Nanos timeout_ns, Nanos poll_ns) {
    StillResult s;
    Transport& t = master.transport();
    const Nanos end = t.now() + timeout_ns;
    for (const auto& [id, model] : servos) {
        for (;;) {
            s.read = read_register(master, id, *model, "moving");
            if (!s.read.ok()) return s;
            if (s.read.raw == 0) break;
            if (t.now() >= end) {
                s.moving_id = id;
                return s;
            }
            t.pause(poll_ns);
        }
    }
    return s;
}

}  // namespace arm
