#include "arm/monitor/position_reader.hpp"

#include <fmt/format.h>

#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/reply_errors.hpp"
#include "arm/registry/registry.hpp"

namespace arm::monitor {

namespace {

//! Every registry model has one (WatchPlan.EveryModelsSpanCoversItsRegistersAndUnitsAgree holds
//! them to it); a servo without a model or one is planned out (plan_position_reads).
const registry::Register& present_position(const setup::Servo& s) { return *s.model->find("present_position"); }

bool readable(const setup::Servo& s) { return s.model && s.model->find("present_position"); }

bool same_place(const std::vector<setup::Servo>& servos, const std::vector<size_t>& which) {
    for (size_t i : which) {
        const registry::Register& a = present_position(servos[which[0]]);
        const registry::Register& b = present_position(servos[i]);
        if (a.address != b.address || a.size != b.size) return false;
    }
    return true;
}

PlannedRead read_each(const setup::Servo& s, size_t index) {
    const registry::Register& r = present_position(s);
    PlannedRead p;
    p.kind = ReadKind::each;
    p.protocol = s.protocol;
    p.servos = {index};
    const auto id = static_cast<std::uint8_t>(s.id);
    p.packet = s.protocol == 2 ? dxl2::read(id, r.address, r.size)
                               : dxl::read(id, static_cast<std::uint8_t>(r.address), r.size);
    return p;
}

PlannedRead read_together(const std::vector<setup::Servo>& servos, const std::vector<size_t>& which, bool fast) {
    PlannedRead p;
    p.protocol = 2;
    p.servos = which;
    if (same_place(servos, which)) {
        p.kind = fast ? ReadKind::fast_sync_read : ReadKind::sync_read;
        std::vector<std::uint8_t> ids;
        for (size_t i : which) ids.push_back(static_cast<std::uint8_t>(servos[i].id));
        const registry::Register& r = present_position(servos[which[0]]);
        p.packet = dxl2::sync_read(r.address, r.size, ids, fast);
    } else {
        p.kind = fast ? ReadKind::fast_bulk_read : ReadKind::bulk_read;
        std::vector<dxl2::BulkReadEntry> entries;
        for (size_t i : which) {
            const registry::Register& r = present_position(servos[i]);
            entries.push_back({static_cast<std::uint8_t>(servos[i].id), r.address, r.size});
        }
        p.packet = dxl2::bulk_read(entries, fast);
    }
    return p;
}

}  // namespace

std::string_view to_string(ReadKind k) {
    switch (k) {
        case ReadKind::fast_sync_read: return "fast-sync-read";
        case ReadKind::sync_read: return "sync-read";
        case ReadKind::fast_bulk_read: return "fast-bulk-read";
        case ReadKind::bulk_read: return "bulk-read";
        case ReadKind::each: return "read";
    }
    return "?";
}

std::vector<PlannedRead> plan_position_reads(const std::vector<setup::Servo>& servos, ReadPreference preference) {
    std::vector<PlannedRead> plan;
    std::vector<size_t> two;
    for (size_t i = 0; i < servos.size(); ++i) {
        if (!readable(servos[i])) continue;  // never a value: counted missing in every sample
        if (servos[i].protocol == 2 && preference != ReadPreference::each) two.push_back(i);
        else plan.push_back(read_each(servos[i], i));
    }
    // One servo alone is one READ: a sync read of one costs more bytes for the same answer.
    if (two.size() == 1) plan.insert(plan.begin(), read_each(servos[two[0]], two[0]));
    else if (!two.empty()) plan.insert(plan.begin(), read_together(servos, two, preference == ReadPreference::fast));
    return plan;
}

PositionReader::PositionReader(Transport& transport, std::vector<setup::Servo> servos, const setup::LinkOptions& link,
                               ReadPreference preference)
    : servos_(std::move(servos)), plan_(plan_position_reads(servos_, preference)) {
    master1_.emplace(transport, setup::master_options(1, transport.baud(), link, nullptr));
    master2_.emplace(transport, setup::master_options(2, transport.baud(), link, nullptr));
    for (const setup::Servo& s : servos_)
        if (s.protocol == 2 && s.model) master2_->set_servo_model(s.id, *s.model);
}

bool PositionReader::take(int protocol, const std::vector<std::uint8_t>& packet, const std::vector<size_t>& servos,
                          PositionSample& out) {
    BusMaster& m = protocol == 2 ? *master2_ : *master1_;
    const TransactionResult r = m.send(packet);
    ++out.transactions;
    if (r.status == TransactionStatus::gone || r.status == TransactionStatus::io_error) {
        out.port_failed = true;
        out.problem = r.message;
        return false;
    }
    if (r.status != TransactionStatus::ok && out.problem.empty()) out.problem = r.message;
    // Matched by id: a transaction that lost one servo's reply may still carry the others'.
    for (const Reply& reply : r.replies)
        for (size_t i : servos) {
            if (servos_[i].id != reply.id) continue;
            // A servo that failed the read says so in its error byte (2.0: an error number, its
            // slot's data zeros; 1.0: an instruction or range bit): no value. The alert bit
            // alone (a hardware error) does not void the position.
            const bool failed = protocol == 2 ? dxl2::error_number(reply.error) != dxl2::ErrorNumber::none
                                              : protocol::failing_error_bits(Protocol::dynamixel1, reply.error) != 0;
            if (failed) {
                if (out.problem.empty())
                    out.problem = fmt::format("id {} answered the read with error {}", reply.id,
                                              protocol::error_names(protocol == 2 ? Protocol::dynamixel2 : Protocol::dynamixel1, reply.error));
                continue;
            }
            out.raw[i] = registry::decode_value(present_position(servos_[i]), reply.data);
        }
    return true;
}

PositionSample PositionReader::read() {
    PositionSample out;
    out.raw.assign(servos_.size(), std::nullopt);
    take_all(out);
    for (const auto& v : out.raw) out.missing += !v;
    return out;
}

void PositionReader::take_all(PositionSample& out) {
    for (const PlannedRead& p : plan_) {
        if (!take(p.protocol, p.packet, p.servos, out)) return;
        // One servo that does not answer a multi-servo read loses the others' values too (a
        // fast read's combined reply is never finished; a sync read's later servos wait for its
        // status): a READ each then finds which one it is and keeps the rest.
        if (p.kind == ReadKind::each) continue;
        for (size_t i : p.servos)
            if (!out.raw[i] && !take(2, read_each(servos_[i], i).packet, {i}, out)) return;
    }
}

}  // namespace arm::monitor
