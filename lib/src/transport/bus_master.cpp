// The bus master (bus.hpp).
#include "arm/transport/bus_master.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/reply_errors.hpp"
#include "transport/collected.hpp"

namespace arm {

namespace {
// A broadcast PING is answered by at most this many servos (ids 0..252).
constexpr size_t kMaxPingReplies = dxl2::kMaxId + 1;
// Status Return Level 2, every instruction answered: the initial value on every page, assumed for
// a servo of unknown model (waiting for a reply that does not come costs a timeout, not a loss).
constexpr int kAnswersEverything = 2;
// Status Return Level 1 and above answer reads (e-manual, Status Return Level).
constexpr int kAnswersReads = 1;
}  // namespace

Nanos wire_time_ns(size_t bytes, int baud) {
    if (baud <= 0) return 0;
    return static_cast<Nanos>(std::llround(static_cast<double>(bytes) * 10.0 * 1e9 / baud));
}

Nanos reply_timeout_ns(const BusTiming& t, size_t request_bytes, std::span<const ExpectedReply> replies) {
    Nanos total = wire_time_ns(request_bytes, t.baud);
    for (const ExpectedReply& r : replies) {
        const size_t count = r.every_id ? kMaxPingReplies : 1;
        total += wire_time_ns(count * (r.size + r.stuffing_margin), t.baud) +
                 static_cast<Nanos>((t.return_delay_us + t.slot_us) * 1e3);
    }
    return total + static_cast<Nanos>(t.latency_ms * 1e6);
}

BusTiming model_timing(const Model& model, int baud, double latency_ms) {
    BusTiming t;
    t.baud = baud > 0 ? baud : model.serial.baud;
    t.return_delay_us = model.serial.return_delay_us;
    t.latency_ms = latency_ms;
    // docs/dc-protocol.md: a 2 ms slot at 115200 baud (about 23 byte times), scaled with the baud.
    t.slot_us = model.protocol == Protocol::dc ? 2000.0 * 115200.0 / t.baud : 0.0;
    return t;
}

BusMaster::BusMaster(Transport& transport, BusMasterOptions options)
    : transport_(transport), options_(std::move(options)) {}

int BusMaster::status_return_level(int id) const {
    if (auto it = status_return_level_.find(id); it != status_return_level_.end()) return it->second;
    const int broadcast = options_.protocol == Protocol::dynamixel2 ? dxl2::kBroadcastId : dxl::kBroadcastId;
    if (auto it = status_return_level_.find(broadcast); it != status_return_level_.end()) return it->second;
    if (options_.protocol == Protocol::dynamixel2) {
        // The model's initial value (2 on every 2.0 page of the registry), 2 for an unknown model.
        const registry::ServoModel* m = servo_model(id);
        const registry::Register* r = m ? m->find("status_return_level") : nullptr;
        return r && r->default_value ? static_cast<int>(*r->default_value) : kAnswersEverything;
    }
    // The RX-64 factory default: every instruction answered.
    return *dxl::register_at(dxl::addr::status_return_level)->default_value;
}

namespace {

// A Protocol 1.0 BULK_READ (e-manual, docs/en/dxl/protocol1.md, Bulk Read): one status per
// listed servo, each id's first entry only, in the order of the request, each with the bytes its
// entry reads. Each servo answers after the one before it, so a servo that answers no read
// (status return level 0) silences the ones listed after it too.
std::vector<ExpectedReply> expected_bulk_read_dxl1(const BusMaster& master, const dxl::PacketView& request) {
    std::vector<ExpectedReply> out;
    const dxl::BulkReadView v = dxl::bulk_read_view(request);
    for (std::size_t i = 0; i < v.count; ++i) {
        const dxl::BulkReadEntry e = v.entry(i);
        if (std::any_of(out.begin(), out.end(), [&](const ExpectedReply& x) { return x.id == e.id; })) continue;
        if (master.status_return_level(e.id) < kAnswersReads) break;
        out.push_back({e.id, dxl::kMinPacketSize + e.length});
    }
    return out;
}

}  // namespace

std::vector<ExpectedReply> BusMaster::expected_replies(std::span<const std::uint8_t> packet) const {
    std::vector<ExpectedReply> out;
    if (options_.protocol == Protocol::dc) {
        if (!packet.empty() && packet[0] == dc::kStartCode) {
            auto d = dc::decode_arm_packet(packet);
            if (d.ok())
                for (const dc::JointCommand& c : d.value.entries()) out.push_back({c.id, dc::kArmStatusSize});
            return out;
        }
        auto d = dc::decode_joint_request(packet);
        if (d.ok() && dc::expects_reply(d.value)) out.push_back({d.value.id, dc::status_size(d.value.instr)});
        return out;
    }
    if (options_.protocol == Protocol::dynamixel2) return expected_replies_dxl2(packet);
    const dxl::ParseResult r = dxl::parse_instruction(packet);
    if (r.status != dxl::ParseStatus::ok) return out;
    if (r.packet.code == std::uint8_t(dxl::Instruction::bulk_read)) return expected_bulk_read_dxl1(*this, r.packet);
    // A unicast ACTION is answered too (DynamixelSDK does not wait for it, which leaves the
    // status as stale input that a following READ of the same id could mistake for its own reply).
    const std::optional<dxl::StatusShape> shape = dxl::status_shape(r.packet);
    if (shape && status_return_level(shape->id) >= shape->min_return_level)
        out.push_back({shape->id, shape->size()});
    return out;
}

void BusMaster::note_sent(std::span<const std::uint8_t> packet) {
    if (options_.protocol != Protocol::dynamixel1) return;
    const dxl::ParseResult r = dxl::parse_instruction(packet);
    if (r.status != dxl::ParseStatus::ok) return;
    constexpr unsigned kLevelAddress = dxl::addr::status_return_level;
    const auto set = [&](int id, unsigned address, std::span<const std::uint8_t> data) {
        if (address <= kLevelAddress && kLevelAddress < address + data.size()) {
            if (id == dxl::kBroadcastId) status_return_level_.clear();
            status_return_level_[id] = data[kLevelAddress - address];
        }
    };
    switch (static_cast<dxl::Instruction>(r.packet.code)) {
        case dxl::Instruction::write: set(r.packet.id, r.packet.params[0], r.packet.params.subspan(1)); break;
        case dxl::Instruction::sync_write: {
            const dxl::SyncWriteView v = dxl::sync_write_view(r.packet);
            for (size_t i = 0; i < v.count; ++i) set(v.id(i), v.address, v.data(i));
            break;
        }
        case dxl::Instruction::reset:
            if (r.packet.id == dxl::kBroadcastId) status_return_level_.clear();
            else status_return_level_.erase(r.packet.id);
            break;
        default: break;
    }
}

TransactionResult BusMaster::send(std::span<const std::uint8_t> packet) {
    const std::vector<ExpectedReply> expected = expected_replies(packet);
    TransactionResult r = transact(packet, expected);
    if (r.status == TransactionStatus::ok) {
        if (options_.protocol == Protocol::dynamixel2) note_sent_dxl2(packet, r);
        else note_sent(packet);
    }
    return r;
}

namespace {

TransactionResult failure(TransactionStatus s, const IoResult& io, int attempts) {
    TransactionResult r;
    r.status = s;
    r.message = io.message;
    r.attempts = attempts;
    return r;
}

TransactionStatus io_status(const IoResult& io) {
    return io.status == IoStatus::gone ? TransactionStatus::gone : TransactionStatus::io_error;
}

using detail::awaited_from;
using detail::Collected;
using detail::open_ended;

// The adapter's echo of the request comes first: checks it byte for byte.
void take_echo(std::span<const std::uint8_t> request, Collected& c) {
    size_t consumed = 0;
    while (c.echo_left > 0 && consumed < c.rx.size()) {
        if (c.rx[consumed] != request[c.echo_pos]) c.echo_bad = true;
        ++consumed;
        ++c.echo_pos;
        --c.echo_left;
    }
    c.rx.erase(c.rx.begin(), c.rx.begin() + static_cast<long>(consumed));
    if (c.echo_left == 0 && c.echo_pos > 0) {
        if (c.echo_bad) c.corrupt_in_attempt = true;  // a collision or a garbled line
        else ++c.total_echoes;
        c.echo_pos = 0;
    }
}

// A framed packet with a good checksum: an undeclared echo, the reply one of `expected` waits
// for, or corrupt. A status of the right id but the wrong size or saying the request arrived
// corrupt ends the attempt early like a bad checksum; one of another id (a stray reply, an id
// byte flipped into a checksum-valid packet) is counted and the wait goes on.
void take_packet(const dxl::PacketView& p, std::span<const std::uint8_t> request,
                 std::span<const ExpectedReply> expected, Protocol protocol, Collected& c) {
    if (p.bytes.size() == request.size() && std::equal(p.bytes.begin(), p.bytes.end(), request.begin())) {
        ++c.total_echoes;  // an echoing adapter the user did not declare
        return;
    }
    const bool status = protocol == Protocol::dc ? dc::decode_status(p.bytes).ok()
                                                 : dxl::check_status(p) == dxl::ParseStatus::ok;
    const size_t k = awaited_from(p.id, expected, c);
    const bool awaited = k < expected.size();
    const bool says_corrupt = status && protocol::reports_corrupt_request(protocol, p.code);
    if (!status || !awaited || p.bytes.size() != expected[k].size || says_corrupt) {
        ++c.total_corrupt;
        ++(says_corrupt && awaited ? c.request_corrupt : c.wrong_shape);
        if (awaited) c.corrupt_in_attempt = true;
        return;
    }
    c.have[k] = true;
    // A DC status's fields are no Dynamixel parameters: its data stays empty (dc::decode_status reads it).
    std::vector<std::uint8_t> data;
    if (protocol != Protocol::dc) data.assign(p.params.begin(), p.params.end());
    c.got[k] = {p.id, p.code, std::vector<std::uint8_t>(p.bytes.begin(), p.bytes.end()), std::move(data)};
    ++c.received;
}

// Takes every whole packet off the front of the bytes read; a byte that starts none is dropped.
void take_replies(std::span<const std::uint8_t> request, std::span<const ExpectedReply> expected,
                  Protocol protocol, Collected& c) {
    while (!c.rx.empty()) {
        const dxl::ParseResult pr = dxl::parse_frame(c.rx);
        if (pr.status == dxl::ParseStatus::need_more) break;
        if (pr.status == dxl::ParseStatus::ok) {
            take_packet(pr.packet, request, expected, protocol, c);
            c.rx.erase(c.rx.begin(), c.rx.begin() + static_cast<long>(pr.packet.bytes.size()));
            continue;
        }
        if (pr.status == dxl::ParseStatus::bad_checksum) {
            // Never accepted. Skip one byte only: a flipped LEN byte makes the frame's
            // length wrong, and skipping by it could swallow the next reply's header.
            ++c.total_corrupt;
            c.corrupt_in_attempt = true;
        }
        c.rx.erase(c.rx.begin());
    }
}

void count_rejected(const Collected& c, TransactionResult& res) {
    res.corrupt = c.total_corrupt;
    res.wrong_shape = c.wrong_shape;
    res.request_corrupt = c.request_corrupt;
    res.echoes = c.total_echoes;
}

std::string corrupt_note(int corrupt) {
    return corrupt ? fmt::format(", {} corrupt repl{} rejected", corrupt, corrupt == 1 ? "y" : "ies")
                   : std::string();
}

// What one transaction sends and waits for.
struct Plan {
    std::span<const std::uint8_t> request;
    std::span<const ExpectedReply> expected;
    Nanos timeout = 0;  //!< from the write to the last reply [ns]
    Nanos quiet = 0;    //!< a 2.0 broadcast PING: the replies end after this long without a byte [ns]
};

void take_any_replies(const Plan& plan, Protocol protocol, Collected& c) {
    if (protocol == Protocol::dynamixel2) detail::take_replies_dxl2(plan.request, plan.expected, c);
    else take_replies(plan.request, plan.expected, protocol, c);
}

// One attempt: flush, write, read until every expected reply came (a broadcast PING: until the
// line is quiet) or the deadline passed. nullopt when the port worked (the replies are in `c`;
// t0 = sent, last = last byte read), else the failure.
std::optional<TransactionResult> attempt(Transport& transport, const BusMasterOptions& options, const Plan& plan,
                                         int number, Collected& c, Nanos& t0, Nanos& last) {
    if (IoResult f = transport.discard_input(); f.status != IoStatus::ok)
        return failure(io_status(f), f, number);
    t0 = transport.now();
    if (IoResult w = transport.write(plan.request); w.status != IoStatus::ok)
        return failure(io_status(w), w, number);
    c.start_attempt(options.echo ? plan.request.size() : 0);
    last = transport.now();
    const Nanos deadline = t0 + plan.timeout;
    const bool open = open_ended(plan.expected);
    std::uint8_t buf[512];
    while (open || c.received < plan.expected.size() || c.echo_left > 0) {
        const Nanos until = open ? std::min(deadline, last + plan.quiet) : deadline;
        const Nanos left = until - transport.now();
        if (left <= 0) break;
        IoResult rd = transport.read(buf, left);
        if (rd.status == IoStatus::timeout) break;
        if (rd.status != IoStatus::ok) return failure(io_status(rd), rd, number);
        last = transport.now();
        c.rx.insert(c.rx.end(), buf, buf + rd.count);
        take_echo(plan.request, c);
        take_any_replies(plan, options.protocol, c);
        // One reply expected and it came corrupt: retry now rather than wait out the timeout.
        if (!open && c.corrupt_in_attempt && plan.expected.size() == 1 && c.received == 0 && c.echo_left == 0) break;
    }
    return std::nullopt;
}

// Whether an attempt got all it waits for: every expected reply, or for a broadcast PING at
// least one servo and no corrupt reply that may have hidden another.
bool complete(std::span<const ExpectedReply> expected, const Collected& c) {
    if (open_ended(expected)) return !c.every.empty() && !c.corrupt_in_attempt;
    return c.received == expected.size();
}

// Who a failed transaction did not hear from, for its message.
std::string missing_text(std::span<const ExpectedReply> expected, int missing_id) {
    if (open_ended(expected)) return "any servo (broadcast PING)";
    for (const ExpectedReply& e : expected) {
        if (e.id != missing_id || e.slots.empty()) continue;
        std::string ids;
        for (const FastSlot& s : e.slots) ids += fmt::format("{}{}", ids.empty() ? "" : " ", s.id);
        return fmt::format("the broadcast id {} (the combined fast-read reply of ids {})", missing_id, ids);
    }
    return missing_id >= 0 ? fmt::format("id {}", missing_id) : std::string("the adapter");
}

}  // namespace

TransactionResult BusMaster::transact(std::span<const std::uint8_t> request,
                                      std::span<const ExpectedReply> expected) {
    TransactionResult r = run(request, expected);
    ++totals_.transactions;
    totals_.attempts += r.attempts;
    totals_.corrupt += r.corrupt;
    totals_.wrong_shape += r.wrong_shape;
    totals_.request_corrupt += r.request_corrupt;
    if (r.status != TransactionStatus::ok) ++totals_.failed;
    return r;
}

TransactionResult BusMaster::run(std::span<const std::uint8_t> request, std::span<const ExpectedReply> expected) {
    const BusTiming& timing = options_.timing;
    Plan plan{request, expected, reply_timeout_ns(timing, request.size(), expected), 0};
    if (options_.echo) plan.timeout += wire_time_ns(request.size(), timing.baud);
    if (open_ended(expected)) {
        plan.quiet = broadcast_quiet_ns();
        plan.timeout = std::max(plan.timeout, wire_time_ns(request.size(), timing.baud) + plan.quiet);
    }
    TransactionResult res;
    Collected c(expected.size());
    for (int n = 0; n <= std::max(options_.retries, 0); ++n) {
        Nanos t0 = 0, last = 0;
        if (auto failed = attempt(transport_, options_, plan, n + 1, c, t0, last)) return *failed;
        res.attempts = n + 1;
        res.round_trip_ns = last - t0;
        // Keep what the last attempt got (a DC arm packet with one dead joint: the others).
        res.replies = detail::accepted_replies(expected, c);
        if (complete(expected, c) && !(options_.echo && c.echo_bad)) {
            res.status = TransactionStatus::ok;
            count_rejected(c, res);
            return res;
        }
        res.missing_id = c.missing_id(expected);
    }
    count_rejected(c, res);
    // A broadcast PING that some servos answered is answered, even when a corrupt reply may have
    // hidden another (counted in `corrupt`).
    res.status = open_ended(expected) && !res.replies.empty() ? TransactionStatus::ok : TransactionStatus::no_reply;
    if (res.status == TransactionStatus::ok) return res;
    res.message = fmt::format("{}: no {}reply from {} after {} attempt{} (timeout {:.3f} ms{})",
                              transport_.name(), c.total_corrupt ? "intact " : "", missing_text(expected, res.missing_id),
                              res.attempts, res.attempts == 1 ? "" : "s", static_cast<double>(plan.timeout) * 1e-6,
                              corrupt_note(c.total_corrupt));
    if (options_.echo && res.missing_id < 0 && !open_ended(expected))
        res.message += " (the echo of the request did not match)";
    return res;
}

}  // namespace arm

namespace arm {

namespace {

// A joint's reading: present_position through moving in one READ.
constexpr std::uint8_t kReadFrom = dxl::addr::present_position;
constexpr std::uint8_t kReadLength = dxl::addr::moving + 1 - kReadFrom;  // 11 bytes

const Actuator& actuator_of(const Model& model, int index) {
    return index < bus_joint_count(model) ? model.joints[static_cast<size_t>(index)].actuator
                                          : model.gripper.actuator;
}

// The raw position (and Moving) a reply to the joint READ carries; false when it carries none.
bool take_reading(Protocol protocol, const Reply& reply, JointReading& reading) {
    reading.error = reply.error;
    if (protocol == Protocol::dc) {
        const auto st = dc::decode_status(reply.bytes);
        if (!st.ok() || !st.value.position) return false;
        reading.raw = *st.value.position;
        return true;
    }
    const dxl::ParseResult pr = dxl::parse_status(reply.bytes);
    if (pr.status != dxl::ParseStatus::ok || pr.packet.params.size() != kReadLength) return false;
    reading.raw = pr.packet.params[0] | (pr.packet.params[1] << 8);
    reading.moving = pr.packet.params[dxl::addr::moving - kReadFrom] != 0;
    return true;
}

}  // namespace

JointReadResult read_joint(BusMaster& master, const Model& model, int index) {
    JointReadResult r;
    const Actuator& act = actuator_of(model, index);
    if (act.devices.empty()) {
        // A kinematics-only model has no device to read (the tools refuse it before this).
        r.transaction.status = TransactionStatus::no_reply;
        r.transaction.message = fmt::format("model {} has no device for joint {}", model.name, index + 1);
        return r;
    }
    const BusDevice& dev = act.devices.front();
    std::vector<std::uint8_t> packet;
    if (model.protocol == Protocol::dc) {
        packet = dc::joint_read(static_cast<std::uint8_t>(dev.id));
    } else {
        packet = dxl::read(static_cast<std::uint8_t>(dev.id), kReadFrom, kReadLength);
    }
    r.transaction = master.send(packet);
    if (!r.ok()) return r;
    if (r.transaction.replies.empty() || !take_reading(model.protocol, r.transaction.replies.front(), r.reading)) {
        // No status (a servo whose status return level is 0) or none of the READ's shape: there
        // is nothing to read a position from, and a made-up one must never pass for it.
        r.transaction.status = TransactionStatus::no_reply;
        r.transaction.message = fmt::format("{}: no reading from id {}: {}", master.transport().name(), dev.id,
                                            r.transaction.replies.empty() ? "no status packet came back"
                                                                          : "the reply does not carry the position");
        r.transaction.missing_id = dev.id;
        return r;
    }
    r.reading.angle = raw_to_angle(act, dev, r.reading.raw);
    return r;
}

namespace {

// Polls the joints marked in `polled` (0..n-1, the gripper at kGripperIndex) until none moves and
// each with a goal is within `tolerance` [rad] of it, or `timeout_ns` passes. The first joint still
// off reports.
SettleResult poll_until_still(BusMaster& master, const Model& model, const std::array<bool, kGripperIndex + 1>& polled,
                              const SettleGoals& goals, double tolerance, Nanos timeout_ns, Nanos poll_ns) {
    SettleResult res;
    Transport& tr = master.transport();
    const Nanos start = tr.now();
    std::array<std::optional<int>, kGripperIndex + 1> last_raw;
    for (;;) {
        bool all = true;
        for (int i = 0; i <= kGripperIndex; ++i) {
            if (!polled[i]) continue;
            JointReadResult rd = read_joint(master, model, i);
            if (!rd.ok()) {
                res.status = SettleResult::Status::bus_error;
                res.transaction = std::move(rd.transaction);
                res.joint = i;
                res.elapsed_ns = tr.now() - start;
                return res;
            }
            // DC controllers have no Moving flag: unchanged between two polls means stopped.
            bool moving = rd.reading.moving;
            if (model.protocol == Protocol::dc) moving = !last_raw[i] || *last_raw[i] != rd.reading.raw;
            last_raw[i] = rd.reading.raw;
            const bool at_goal = !goals[i] || std::abs(rd.reading.angle - *goals[i]) <= tolerance;
            if (!at_goal || moving) {
                if (all) {
                    res.joint = i;
                    res.angle = rd.reading.angle;
                    if (goals[i]) res.goal = *goals[i];
                }
                all = false;
            }
        }
        res.elapsed_ns = tr.now() - start;
        if (all) {
            res.status = SettleResult::Status::settled;
            res.joint = -1;
            return res;
        }
        if (res.elapsed_ns >= timeout_ns) {
            res.status = SettleResult::Status::timeout;
            return res;
        }
        tr.pause(poll_ns);
    }
}

}  // namespace

SettleResult wait_until_settled(BusMaster& master, const Model& model, const SettleGoals& goals, double tolerance,
                                Nanos timeout_ns, Nanos poll_ns) {
    std::array<bool, kGripperIndex + 1> polled{};
    for (int i = 0; i <= kGripperIndex; ++i) polled[i] = goals[i].has_value();
    return poll_until_still(master, model, polled, goals, tolerance, timeout_ns, poll_ns);
}

SettleResult wait_until_settled(BusMaster& master, const Model& model,
                                const std::array<std::optional<double>, kThesisJointCount + 1>& goals,
                                double tolerance, Nanos timeout_ns, Nanos poll_ns) {
    SettleGoals all;
    for (int i = 0; i < kThesisJointCount; ++i) all[i] = goals[i];
    all[kGripperIndex] = goals[kThesisJointCount];
    SettleResult r = wait_until_settled(master, model, all, tolerance, timeout_ns, poll_ns);
    if (r.joint == kGripperIndex) r.joint = kThesisJointCount;  // this overload's gripper index
    return r;
}

SettleResult wait_until_stopped(BusMaster& master, const Model& model, Nanos timeout_ns, Nanos poll_ns) {
    std::array<bool, kGripperIndex + 1> polled{};
    for (int i = 0; i < joint_count(model); ++i) polled[i] = true;  // the joints, not the gripper
    return poll_until_still(master, model, polled, {}, 0.0, timeout_ns, poll_ns);
}

}  // namespace arm
