#include "arm/monitor/sample.hpp"

#include <fmt/format.h>

#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/reply_errors.hpp"

namespace arm::monitor {

std::string_view to_string(SampleState s) {
    switch (s) {
        case SampleState::ok: return "ok";
        case SampleState::no_reply: return "no_reply";
        case SampleState::short_reply: return "short_reply";
        case SampleState::port_failed: return "port_failed";
    }
    return "?";
}

Sample decode_sample(const WatchPlan& plan, std::uint8_t status_error, std::span<const std::uint8_t> data) {
    Sample s;
    s.id = plan.id;
    s.status_error = status_error;
    if (data.size() < plan.length) {
        s.state = SampleState::short_reply;
        s.problem = fmt::format("id {} answered with {} of the {} bytes asked for", plan.id, data.size(), plan.length);
        return s;
    }
    s.state = SampleState::ok;
    for (size_t i = 0; i < kQuantityCount; ++i) {
        const registry::Register* r = plan.registers[i];
        if (!r) continue;
        s.raw[i] = registry::decode_value(*r, data.subspan(r->address - plan.first_address, r->size));
    }
    return s;
}

std::vector<std::uint8_t> watch_read_packet(const WatchPlan& plan) {
    const auto id = static_cast<std::uint8_t>(plan.id);
    if (plan.model->protocol == 2) return dxl2::read(id, plan.first_address, plan.length);
    // Protocol 1.0 addresses and lengths are one byte; every 1.0 table ends below address 256.
    return dxl::read(id, static_cast<std::uint8_t>(plan.first_address), static_cast<std::uint8_t>(plan.length));
}

Sample poll_servo(BusMaster& master, const WatchPlan& plan) {
    const TransactionResult r = master.send(watch_read_packet(plan));
    if (r.status == TransactionStatus::gone || r.status == TransactionStatus::io_error) {
        Sample s;
        s.id = plan.id;
        s.state = SampleState::port_failed;
        s.problem = r.message;
        return s;
    }
    if (r.status != TransactionStatus::ok || r.replies.empty()) {
        Sample s;
        s.id = plan.id;
        s.state = SampleState::no_reply;
        s.problem = r.replies.empty() && r.status == TransactionStatus::ok
                        ? fmt::format("id {} answers no READ (status return level 0)", plan.id)
                        : r.message;
        return s;
    }
    return decode_sample(plan, r.replies[0].error, r.replies[0].data);
}

std::string fault_text(const WatchPlan& plan, const Sample& sample) {
    std::string text;
    const auto add = [&](const std::string& part) {
        if (part.empty() || part == "none") return;
        if (!text.empty()) text += '|';
        text += part;
    };
    constexpr size_t kHardwareError = quantity_index("hardware_error");
    if (const registry::Register* r = plan.registers[kHardwareError]; r && sample.raw[kHardwareError].value_or(0) != 0)
        add(registry::flag_text(*r, *sample.raw[kHardwareError]));
    if (plan.model->protocol == 2) {
        // The alert bit only says what hardware_error_status then spells out.
        if (dxl2::error_number(sample.status_error) != dxl2::ErrorNumber::none)
            add(dxl2::error_text(static_cast<std::uint8_t>(sample.status_error & ~dxl2::kAlertBit)));
    } else if (sample.status_error) {
        add(protocol::error_names(Protocol::dynamixel1, sample.status_error));
    }
    return text;
}

}  // namespace arm::monitor
