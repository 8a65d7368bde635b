// Protocol 2.0 in the bus master (bus_master.hpp): the replies each instruction calls for, the
// status return level tracked from what the master sends, and 2.0 statuses taken off the line.
// Facts from the ROBOTIS e-manual, docs/en/dxl/protocol2.md (ROBOTIS-GIT/emanual): the status
// packet, each instruction's status (PING: model number and firmware version; SYNC_READ and
// BULK_READ: one status per servo in the order of the request; FAST_SYNC_READ and FAST_BULK_READ:
// one combined status from the broadcast id, unstuffed), and the Status Return Level register of
// the model's page (docs/en/dxl/x/xm430-w350.md, Status Return Level(68): 0 answers PING only,
// 1 PING and READ, 2 every instruction; a broadcast is answered only by PING and the reads).
#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/reply_errors.hpp"
#include "arm/registry/registry.hpp"
#include "transport/collected.hpp"

namespace arm {
namespace {

using dxl2::Instruction;

// A status carrying `n` data bytes is n + 11 bytes before stuffing: header 4, id, LEN 2, INST,
// ERR, data, CRC 2.
constexpr size_t kStatusOverhead = 11;
// A combined fast-read reply: header 4, id, LEN 2, INST, then per servo ERR, ID, data, CRC 2.
constexpr size_t kFastReplyHead = 8, kFastSlotOverhead = 4;
// PING's status data: model number (2 bytes), firmware version (1).
constexpr size_t kPingData = 3;
// Status Return Level values: the least level that answers PING, the reads, everything.
constexpr int kAnswersReads = 1, kAnswersAll = 2;

std::uint16_t u16(std::span<const std::uint8_t> p, size_t at) {
    return static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8));
}

ExpectedReply status_of(int id, size_t data_length) {
    ExpectedReply e;
    e.id = id;
    e.size = kStatusOverhead + data_length;
    // Stuffing adds one FD per FF FF FD in INST, ERR and the data: at most one per three bytes.
    e.stuffing_margin = (2 + data_length) / 3;
    return e;
}

// The (id, length) of each servo a SYNC or BULK read (fast or not) names, in request order.
std::vector<FastSlot> read_parts(Instruction code, std::span<const std::uint8_t> p) {
    std::vector<FastSlot> parts;
    if (code == Instruction::sync_read || code == Instruction::fast_sync_read) {
        if (p.size() < 4) return parts;
        const std::uint16_t length = u16(p, 2);
        for (size_t at = 4; at < p.size(); ++at) parts.push_back({p[at], length});
        return parts;
    }
    for (size_t at = 0; at + 5 <= p.size(); at += 5) parts.push_back({p[at], u16(p, at + 3)});
    return parts;
}

bool is_fast(Instruction code) { return code == Instruction::fast_sync_read || code == Instruction::fast_bulk_read; }

bool is_multi_read(Instruction code) {
    return code == Instruction::sync_read || code == Instruction::bulk_read || is_fast(code);
}

// Whether the servos carried the request out: a status with an error number says its servo
// refused it, and left its table as it was.
bool carried_out(const TransactionResult& result) {
    return std::none_of(result.replies.begin(), result.replies.end(), [](const Reply& r) {
        return dxl2::error_number(r.error) != dxl2::ErrorNumber::none;
    });
}

}  // namespace

std::vector<ExpectedReply> BusMaster::expected_replies_dxl2(std::span<const std::uint8_t> packet) const {
    std::vector<ExpectedReply> out;
    const dxl2::ParseResult r = dxl2::parse_packet(packet);
    if (r.status != dxl2::ParseStatus::ok || r.frame.is_status()) return out;
    const dxl2::Frame& f = r.frame;
    const std::optional<Instruction> code = dxl2::instruction_from_byte(f.instruction);
    if (f.id == dxl2::kBroadcastId) {
        if (code == Instruction::ping) {
            out.push_back(status_of(dxl2::kBroadcastId, kPingData));
            out.back().every_id = true;
        } else if (code && is_multi_read(*code)) {
            const std::vector<FastSlot> parts = read_parts(*code, f.params);
            const auto answers = [&](const FastSlot& s) { return status_return_level(s.id) >= kAnswersReads; };
            if (is_fast(*code)) {
                // One reply built by all of them: it comes only when every servo takes part.
                if (parts.empty() || !std::all_of(parts.begin(), parts.end(), answers)) return out;
                ExpectedReply e{dxl2::kBroadcastId, kFastReplyHead, 0, false, parts};
                for (const FastSlot& s : parts) e.size += kFastSlotOverhead + s.length;
                out.push_back(std::move(e));
            } else {
                // Each servo answers after the status of the one before it (e-manual, Sync Read:
                // in the order of the request): a silent one silences those after it.
                for (const FastSlot& s : parts) {
                    if (!answers(s)) break;
                    out.push_back(status_of(s.id, s.length));
                }
            }
        }
        return out;  // broadcast writes, ACTION, REBOOT, ...: never answered
    }
    if (f.id > dxl2::kMaxId) return out;
    const int level = status_return_level(f.id);
    if (code == Instruction::ping) {
        out.push_back(status_of(f.id, kPingData));  // at every level
    } else if (code == Instruction::read) {
        // A READ whose parameters are not ADDR(2) LEN(2) is answered with an error, no data.
        if (level >= kAnswersReads) out.push_back(status_of(f.id, f.params.size() == 4 ? u16(f.params, 2) : 0));
    } else if (!code || !is_multi_read(*code)) {
        // Every other instruction, and an undefined one (the instruction error), at level 2. A
        // multi-servo read sent to one id is not carried out.
        if (level >= kAnswersAll) out.push_back(status_of(f.id, 0));
    }
    return out;
}

void BusMaster::set_servo_model(int id, const registry::ServoModel& model) { servo_models_[id] = &model; }

const registry::ServoModel* BusMaster::servo_model(int id) const {
    if (auto it = servo_models_.find(id); it != servo_models_.end()) return it->second;
    return options_.servo_model;
}

Nanos BusMaster::broadcast_quiet_ns() const {
    // Each servo answers in the slot of its id (ids 0..252, one PING status each), so a quiet
    // line says nothing about the ids above: servos 1 and 200 leave 198 empty slots between them.
    const auto longest_delay = static_cast<Nanos>(registry::longest_return_delay_us() * 1e3);
    return longest_delay + wire_time_ns((dxl2::kMaxId + 1) * dxl2::kPingStatusSize, options_.timing.baud) +
           static_cast<Nanos>(options_.timing.latency_ms * 1e6);
}

void BusMaster::note_write_dxl2(int id, unsigned address, std::span<const std::uint8_t> data) {
    if (id == dxl2::kBroadcastId) {
        // Every servo takes a broadcast WRITE: those the master knows by their models, the others
        // by the default model (the broadcast entry).
        std::vector<int> known;
        for (const auto& [k, m] : servo_models_) known.push_back(k);
        for (const auto& [k, l] : status_return_level_)
            if (k != dxl2::kBroadcastId) known.push_back(k);
        for (int k : known) note_write_dxl2(k, address, data);
    }
    const registry::ServoModel* model = servo_model(id);
    if (!model) return;
    const auto covers = [&](const registry::Register* reg) {
        return reg && reg->address >= address && reg->address < address + data.size();
    };
    if (const registry::Register* level = model->find("status_return_level"); covers(level))
        status_return_level_[id] = data[level->address - address];
    // A new ID: what the master knows of the servo moves with it.
    if (const registry::Register* reg = model->find("id"); covers(reg) && id != dxl2::kBroadcastId) {
        const int to = data[reg->address - address];
        if (to == id) return;
        servo_models_[to] = model;
        servo_models_.erase(id);
        if (auto it = status_return_level_.find(id); it != status_return_level_.end()) {
            status_return_level_[to] = it->second;
            status_return_level_.erase(id);
        } else {
            status_return_level_.erase(to);
        }
    }
}

void BusMaster::note_restart_dxl2(int id, bool factory_reset) {
    // REBOOT sets the RAM area to its initial values, FACTORY_RESET the whole table (e-manual,
    // Reboot and Factory Reset): the level goes back to its initial value where it is reset.
    const auto reset = [&](int k) {
        const registry::ServoModel* m = servo_model(k);
        const registry::Register* level = m ? m->find("status_return_level") : nullptr;
        if (factory_reset || !level || level->area == registry::Area::ram) status_return_level_.erase(k);
        registered_.erase(k);
    };
    if (id != dxl2::kBroadcastId) {
        reset(id);
        return;
    }
    std::vector<int> known;
    for (const auto& [k, l] : status_return_level_) known.push_back(k);
    for (int k : known) reset(k);
    registered_.clear();
}

void BusMaster::note_sent_dxl2(std::span<const std::uint8_t> packet, const TransactionResult& result) {
    const dxl2::ParseResult r = dxl2::parse_packet(packet);
    if (r.status != dxl2::ParseStatus::ok || r.frame.is_status()) return;
    const dxl2::Frame& f = r.frame;
    const std::span<const std::uint8_t> p = f.params;
    const std::optional<Instruction> code = dxl2::instruction_from_byte(f.instruction);
    if (!code || !carried_out(result)) return;
    switch (*code) {
        case Instruction::ping:
            // A PING's status names the servo's model: the registry says where its registers are.
            for (const Reply& rep : result.replies) {
                if (rep.data.size() != kPingData) continue;
                const registry::ServoModel* m = registry::servo_by_number(u16(rep.data, 0));
                if (m && m->protocol == 2) servo_models_[rep.id] = m;
            }
            break;
        case Instruction::write:
            if (p.size() > 2) note_write_dxl2(f.id, u16(p, 0), p.subspan(2));
            break;
        case Instruction::reg_write:
            if (p.size() > 2) registered_[f.id].assign(p.begin(), p.end());
            break;
        case Instruction::action:
            for (auto it = registered_.begin(); it != registered_.end();) {
                if (f.id != dxl2::kBroadcastId && it->first != f.id) {
                    ++it;
                    continue;
                }
                const std::vector<std::uint8_t> held = std::move(it->second);
                const int id = it->first;
                it = registered_.erase(it);
                note_write_dxl2(id, u16(held, 0), std::span(held).subspan(2));
            }
            break;
        case Instruction::sync_write:
            if (p.size() < 4) break;
            for (size_t at = 4, n = u16(p, 2); n > 0 && at + 1 + n <= p.size(); at += 1 + n)
                note_write_dxl2(p[at], u16(p, 0), p.subspan(at + 1, n));
            break;
        case Instruction::bulk_write:
            for (size_t at = 0; at + 5 <= p.size() && at + 5 + u16(p, at + 3) <= p.size(); at += 5 + u16(p, at + 3))
                note_write_dxl2(p[at], u16(p, at + 1), p.subspan(at + 5, u16(p, at + 3)));
            break;
        case Instruction::reboot: note_restart_dxl2(f.id, false); break;
        case Instruction::factory_reset: note_restart_dxl2(f.id, true); break;
        default: break;
    }
}

namespace detail {
namespace {

// Whether an intact status is the reply `e` waits for.
bool fits_shape(const dxl2::Frame& f, const dxl2::Reply& reply, const ExpectedReply& e) {
    if (!e.slots.empty()) {
        if (f.size != e.size) return false;
        std::vector<std::uint16_t> lengths;
        for (const FastSlot& s : e.slots) lengths.push_back(s.length);
        const auto slots = dxl2::fast_read_slots(f, lengths);
        if (!slots) return false;
        for (size_t i = 0; i < slots->size(); ++i)
            if ((*slots)[i].id != e.slots[i].id) return false;
        return true;
    }
    if (reply.data.size() + kStatusOverhead == e.size) return true;
    // A servo that cannot carry the request out (a READ of an undefined address: the access
    // error) says so without data.
    return reply.data.empty() && dxl2::error_number(reply.error) != dxl2::ErrorNumber::none;
}

// A status saying the request reached the servo with a bad CRC: not carried out, so no answer.
bool says_request_corrupt(std::uint8_t error) { return protocol::reports_corrupt_request(Protocol::dynamixel2, error); }

void reject(Collected& c, bool awaited, bool says_corrupt) {
    ++c.total_corrupt;
    ++(says_corrupt && awaited ? c.request_corrupt : c.wrong_shape);
    if (awaited) c.corrupt_in_attempt = true;
}

// A broadcast PING's replies: a PING status from any servo id, each id once.
void take_ping_status(const dxl2::Frame& f, const std::optional<dxl2::Reply>& reply,
                      std::span<const std::uint8_t> bytes, Collected& c) {
    const bool says_corrupt = reply && says_request_corrupt(reply->error);
    if (!reply || f.id > dxl2::kMaxId || reply->data.size() != kPingData || says_corrupt) {
        reject(c, true, says_corrupt);
        return;
    }
    const auto same = [&](const Reply& r) { return r.id == f.id; };
    if (std::any_of(c.every.begin(), c.every.end(), same)) return;  // heard on an earlier attempt
    c.every.push_back({f.id, reply->error, std::vector<std::uint8_t>(bytes.begin(), bytes.end()), reply->data});
    ++c.received;
}

// One intact 2.0 packet: an undeclared echo of the request, an awaited status, or corrupt.
void take_status(const dxl2::Frame& f, std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> request,
                 std::span<const ExpectedReply> expected, Collected& c) {
    if (bytes.size() == request.size() && std::equal(bytes.begin(), bytes.end(), request.begin())) {
        ++c.total_echoes;
        return;
    }
    const std::optional<dxl2::Reply> reply = dxl2::status_reply(f);
    if (open_ended(expected)) {
        take_ping_status(f, reply, bytes, c);
        return;
    }
    const size_t k = reply ? awaited_from(f.id, expected, c) : expected.size();
    const bool awaited = k < expected.size();
    const bool says_corrupt = reply && !f.is_fast_read_reply() && says_request_corrupt(reply->error);
    if (!awaited || says_corrupt || !fits_shape(f, *reply, expected[k])) {
        reject(c, awaited, says_corrupt);
        return;
    }
    c.have[k] = true;
    c.got[k] = {f.id, reply->error, std::vector<std::uint8_t>(bytes.begin(), bytes.end()), reply->data};
    ++c.received;
}

}  // namespace

void take_replies_dxl2(std::span<const std::uint8_t> request, std::span<const ExpectedReply> expected, Collected& c) {
    while (!c.rx.empty()) {
        const dxl2::ParseResult pr = dxl2::parse_packet(c.rx);
        if (pr.status == dxl2::ParseStatus::incomplete) break;
        if (pr.status == dxl2::ParseStatus::ok) {
            take_status(pr.frame, std::span(c.rx).first(pr.frame.size), request, expected, c);
            c.rx.erase(c.rx.begin(), c.rx.begin() + static_cast<long>(pr.frame.size));
            continue;
        }
        if (pr.status == dxl2::ParseStatus::bad_crc) {
            // Never accepted; one byte skipped, as a flipped LEN byte makes the size wrong.
            ++c.total_corrupt;
            c.corrupt_in_attempt = true;
        }
        c.rx.erase(c.rx.begin());
    }
}

std::vector<Reply> accepted_replies(std::span<const ExpectedReply> expected, const Collected& c) {
    if (open_ended(expected)) {
        std::vector<Reply> every = c.every;
        std::sort(every.begin(), every.end(), [](const Reply& a, const Reply& b) { return a.id < b.id; });
        return every;
    }
    std::vector<Reply> out;
    for (size_t k = 0; k < expected.size(); ++k) {
        if (!c.have[k]) continue;
        if (expected[k].slots.empty()) {
            out.push_back(c.got[k]);
            continue;
        }
        std::vector<std::uint16_t> lengths;
        for (const FastSlot& s : expected[k].slots) lengths.push_back(s.length);
        const dxl2::ParseResult pr = dxl2::parse_packet(c.got[k].bytes);
        for (const dxl2::Reply& s : dxl2::fast_read_slots(pr.frame, lengths).value_or(std::vector<dxl2::Reply>{}))
            out.push_back({s.id, s.error, c.got[k].bytes, s.data});
    }
    return out;
}

}  // namespace detail
}  // namespace arm
