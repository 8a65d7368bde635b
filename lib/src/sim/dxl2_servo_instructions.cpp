// The Protocol 2.0 instructions of a simulated servo (dxl2_servo.hpp), as the ROBOTIS e-manual
// describes them (docs/en/dxl/protocol2.md, Instruction Details).
#include <algorithm>
#include <cmath>

#include "arm/protocol/dxl2.hpp"
#include "arm/sim/dxl2_servo.hpp"
#include "sim/dxl2_motion.hpp"
#include "sim/dxl2_table.hpp"

namespace arm::sim {
namespace {

using dxl2::ErrorNumber;
using dxl2::Instruction;
constexpr uint8_t err(ErrorNumber e) { return static_cast<uint8_t>(e); }

uint16_t u16(std::span<const uint8_t> p, size_t at) { return static_cast<uint16_t>(p[at] | (p[at + 1] << 8)); }

// Bytes of the combined fast-read reply before its first slot (header, id, LEN, INST), and
// each slot's bytes besides its data (error, id, CRC 2).
constexpr size_t kFastReplyHead = 8, kSlotOverhead = 4;

//! One servo's part of a multi-servo read: where it is in the request and what it reads.
struct ReadPart {
    size_t index = 0;      //!< its place among the servos of the request
    uint8_t previous = 0;  //!< the id before it
    size_t before = 0;     //!< slot bytes of the servos before it (error, id, data, CRC each)
    size_t total = 0;      //!< slot bytes of every servo
    uint16_t address = 0, length = 0;
};

//! This servo's part of a SYNC_READ / FAST_SYNC_READ (ADDR LEN ID...), or nullopt.
std::optional<ReadPart> sync_part(std::span<const uint8_t> p, uint8_t id) {
    if (p.size() < 5) return std::nullopt;
    ReadPart part;
    part.address = u16(p, 0);
    part.length = u16(p, 2);
    const auto ids = p.subspan(4);
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it == ids.end()) return std::nullopt;
    part.index = static_cast<size_t>(it - ids.begin());
    part.previous = part.index ? ids[part.index - 1] : 0;
    part.before = part.index * (kSlotOverhead + part.length);
    part.total = ids.size() * (kSlotOverhead + part.length);
    return part;
}

//! This servo's part of a BULK_READ / FAST_BULK_READ ({ID ADDR LEN}...), or nullopt.
std::optional<ReadPart> bulk_part(std::span<const uint8_t> p, uint8_t id) {
    constexpr size_t kEntry = 5;
    if (p.empty() || p.size() % kEntry != 0) return std::nullopt;
    std::optional<ReadPart> mine;
    size_t total = 0;
    for (size_t i = 0; i < p.size() / kEntry; ++i) {
        const auto e = p.subspan(i * kEntry, kEntry);
        if (e[0] == id && !mine) {
            mine = ReadPart{i, i ? p[(i - 1) * kEntry] : uint8_t(0), total, 0, u16(e, 1), u16(e, 3)};
        }
        total += kSlotOverhead + u16(e, 3);
    }
    if (mine) mine->total = total;
    return mine;
}

bool is_fast(uint8_t code) {
    return code == uint8_t(Instruction::fast_sync_read) || code == uint8_t(Instruction::fast_bulk_read);
}

}  // namespace

void Dxl2Servo::execute(std::span<const uint8_t> packet, Nanos t) {
    const dxl2::ParseResult r = dxl2::parse_packet(packet);
    // Every request starts afresh: bytes heard before it are not part of its replies, and a
    // servo still waiting for its turn in an earlier multi-servo read gives up.
    heard_.clear();
    std::erase_if(turns_, [](const Turn& turn) {
        return turn.kind != Turn::Kind::at_time || (turn.fast && !turn.first);
    });
    const uint8_t my_id = static_cast<uint8_t>(table_->get("id"));
    const int64_t secondary = table_->get("secondary_id");
    const uint8_t to = r.frame.id;
    const bool mine = to == my_id, broadcast = to == dxl2::kBroadcastId;
    // Secondary (shadow) ID: executed, never answered (_includes/en/dxl/control_table_shadowid.md).
    const bool shadow = !mine && !broadcast && secondary <= dxl2::kMaxId && to == secondary;
    if (!mine && !broadcast && !shadow) return;
    // The level in force when the packet arrived decides its status packet.
    const int64_t level = table_->get("status_return_level");
    const bool answers_read = mine && level >= 1, answers_all = mine && level >= 2;
    if (r.status == dxl2::ParseStatus::bad_crc) {
        if (answers_read) reply(err(ErrorNumber::crc), {}, t);
        return;
    }
    const auto& p = r.frame.params;
    const auto code = dxl2::instruction_from_byte(r.frame.instruction);
    if (!code) {
        if (answers_all) reply(err(ErrorNumber::instruction), {}, t);
        return;
    }
    switch (*code) {
        case Instruction::ping: {
            const auto number = static_cast<uint16_t>(table_->get("model_number"));
            const uint8_t data[] = {uint8_t(number & 0xFF), uint8_t(number >> 8),
                                    uint8_t(table_->get("firmware_version"))};
            if (mine) reply(0, data, t);
            if (broadcast) {
                // Every servo answers a broadcast PING, in ID order: each in the slot of its ID,
                // one ping status long (at least 1 ns, so that an untimed bus keeps the order).
                const Nanos status_ns = line_rate_ > 0 && honor_return_delay_
                                            ? Nanos(dxl2::kPingStatusSize) * 10'000'000'000LL / line_rate_
                                            : 1;
                reply(0, data, t + Nanos(my_id) * status_ns);
            }
            return;
        }
        case Instruction::read:
            if (mine) do_read(p, t);
            return;
        case Instruction::sync_read:
        case Instruction::fast_sync_read:
        case Instruction::bulk_read:
        case Instruction::fast_bulk_read:
            if (broadcast && level >= 1) do_multi_read(r.frame.instruction, p, t);
            return;
        case Instruction::sync_write:
        case Instruction::bulk_write:
            if (broadcast) do_multi_write(r.frame.instruction, p);
            return;
        case Instruction::factory_reset:
            do_factory_reset(p, broadcast, answers_all, t);
            return;
        case Instruction::reboot:
            if (answers_all) reply(0, {}, t, Turn::Then::reboot);
            else finish(Turn::Then::reboot);
            return;
        default: break;
    }
    uint8_t e = 0;
    switch (*code) {
        case Instruction::write:
            e = p.size() < 3 ? err(ErrorNumber::data_length) : do_write(u16(p, 0), std::span(p).subspan(2));
            break;
        case Instruction::reg_write: e = do_reg_write(p); break;
        case Instruction::action: e = do_action(); break;
        case Instruction::clear: e = do_clear(p); break;
        case Instruction::control_table_backup: e = do_backup(p); break;
        default: e = err(ErrorNumber::instruction); break;
    }
    if (answers_all) reply(e, {}, t);
    else finish(Turn::Then::nothing);
}

void Dxl2Servo::do_read(std::span<const uint8_t> p, Nanos t) {
    if (table_->get("status_return_level") < 1) return;
    if (p.size() != 4) {
        reply(err(ErrorNumber::instruction), {}, t);
        return;
    }
    const auto data = table_->read(u16(p, 0), u16(p, 2));
    if (!data) {
        reply(err(ErrorNumber::access), {}, t);
        return;
    }
    reply(0, *data, t);
}

void Dxl2Servo::do_multi_read(uint8_t code, std::span<const uint8_t> p, Nanos t) {
    const uint8_t my_id = static_cast<uint8_t>(table_->get("id"));
    const bool sync = code == uint8_t(Instruction::sync_read) || code == uint8_t(Instruction::fast_sync_read);
    const std::optional<ReadPart> part = sync ? sync_part(p, my_id) : bulk_part(p, my_id);
    if (!part) return;
    // A read longer than the table, or replies longer than a packet can be, is no request a
    // servo can answer: it stays silent rather than send a LEN that does not fit.
    if (part->length > table_->bytes().size() || part->total + dxl2::kMinPacketSize > dxl2::kMaxPacketSize) return;
    const auto data = table_->read(part->address, part->length);
    const uint8_t e = status_error(data ? 0 : err(ErrorNumber::access));
    // A failed read still fills its slot, so that the servos after it stay in step.
    const std::vector<uint8_t> bytes = data ? *data : std::vector<uint8_t>(part->length, 0);
    Turn turn;
    if (is_fast(code)) {
        turn.fast = true;
        turn.first = part->index == 0;
        // LEN: INST, then every slot (the last slot's CRC is the packet's own).
        turn.length = static_cast<uint16_t>(1 + part->total);
        turn.previous_bytes = kFastReplyHead + part->before;
        turn.bytes = {e, my_id};
        turn.bytes.insert(turn.bytes.end(), bytes.begin(), bytes.end());
    } else {
        turn.bytes = dxl2::status(my_id, e, bytes);
        turn.previous_id = part->previous;
    }
    if (part->index == 0) {
        turn.at = t + return_delay();
    } else {
        turn.kind = is_fast(code) ? Turn::Kind::after_bytes : Turn::Kind::after_status;
    }
    queue(std::move(turn));
}

void Dxl2Servo::do_multi_write(uint8_t code, std::span<const uint8_t> p) {
    const uint8_t my_id = static_cast<uint8_t>(table_->get("id"));
    if (code == uint8_t(Instruction::sync_write)) {
        if (p.size() < 4) return;
        const uint16_t address = u16(p, 0), length = u16(p, 2);
        for (size_t at = 4; length > 0 && at + 1 + length <= p.size(); at += 1 + length)
            if (p[at] == my_id) do_write(address, p.subspan(at + 1, length));
        return;
    }
    for (size_t at = 0; at + 5 <= p.size();) {
        const uint16_t length = u16(p, at + 3);
        if (at + 5 + length > p.size()) return;
        if (p[at] == my_id) do_write(u16(p, at + 1), p.subspan(at + 5, length));
        at += 5 + length;
    }
}

uint8_t Dxl2Servo::do_write(uint16_t address, std::span<const uint8_t> data) {
    const int64_t old_offset = table_->get("homing_offset");
    const uint8_t e = table_->write(address, data, dxl2sim::position_limits_apply(*table_));
    if (e) return e;
    react_to_write(address, data.size(), old_offset);
    return 0;
}

void Dxl2Servo::react_to_write(uint16_t address, size_t size, int64_t old_homing_offset) {
    for (std::string_view name : table_->touched(address, size)) {
        if (name == "homing_offset") {
            // Present Position = actual position + Homing Offset: the shaft's reading moves with it.
            shaft_->position += double(table_->get("homing_offset") - old_homing_offset);
        } else if (name == "operating_mode") {
            // A new mode resets the profile and the goal PWM and current to their limits
            // (_includes/en/dxl/control_table_opmode_six_2.md, NOTE).
            table_->set("profile_velocity", 0);
            table_->set("profile_acceleration", 0);
            table_->set("goal_pwm", table_->get("pwm_limit"));
            table_->set("goal_current", table_->get("current_limit"));
        } else if (name == "torque_enable") {
            if (table_->get("torque_enable") != 0 && (table_->get("hardware_error_status") & table_->get("shutdown"))) {
                // After a shutdown only REBOOT switches the torque on again.
                table_->set("torque_enable", 0);
            } else if (table_->get("torque_enable") != 0) {
                // Torque on holds the shaft where it is: the goal becomes the present position.
                table_->set("goal_position", std::llround(shaft_->position));
            }
        } else if (name == "goal_position" && (table_->get("drive_mode") & dxl2sim::kTimeBasedProfileBit)) {
            dxl2sim::plan_timed_profile(*table_, *shaft_);
        }
    }
    dxl2sim::publish_shaft(*table_, *shaft_);
}

uint8_t Dxl2Servo::do_reg_write(std::span<const uint8_t> p) {
    if (p.size() < 3) return err(ErrorNumber::data_length);
    const uint16_t address = u16(p, 0);
    const auto data = p.subspan(2);
    if (const uint8_t e = table_->check_write(address, data, dxl2sim::position_limits_apply(*table_))) return e;
    registered_ = true;
    registered_address_ = address;
    registered_data_.assign(data.begin(), data.end());
    table_->set("registered_instruction", 1);
    return 0;
}

uint8_t Dxl2Servo::do_action() {
    if (!registered_) return err(ErrorNumber::instruction);  // ACTION without REG_WRITE
    registered_ = false;
    table_->set("registered_instruction", 0);
    return do_write(registered_address_, registered_data_);
}

uint8_t Dxl2Servo::do_clear(std::span<const uint8_t> p) {
    if (p.size() != 1 + dxl2::kClearMultiTurnKey.size() || p[0] != 0x01 ||
        !std::equal(dxl2::kClearMultiTurnKey.begin(), dxl2::kClearMultiTurnKey.end(), p.begin() + 1))
        return err(ErrorNumber::result_fail);
    // Only a stopped servo clears (e-manual, Clear: Result Fail while moving).
    if (table_->get("moving") != 0) return err(ErrorNumber::result_fail);
    const double span = dxl2sim::ticks_per_rev(*table_);
    shaft_->position = std::fmod(std::fmod(shaft_->position, span) + span, span);
    table_->set("goal_position", std::llround(shaft_->position));
    dxl2sim::publish_shaft(*table_, *shaft_);
    return 0;
}

uint8_t Dxl2Servo::do_backup(std::span<const uint8_t> p) {
    // Models whose pages list no Backup Ready (147) have no backup area.
    if (!table_->has("backup_ready")) return err(ErrorNumber::instruction);
    if (p.size() != 1 + dxl2::kBackupKey.size() ||
        !std::equal(dxl2::kBackupKey.begin(), dxl2::kBackupKey.end(), p.begin() + 1))
        return err(ErrorNumber::result_fail);
    if (table_->get("torque_enable") != 0) return err(ErrorNumber::access);
    if (p[0] == uint8_t(dxl2::BackupOperation::store)) {
        backup_ = table_->bytes();
        table_->set("backup_ready", 1);
        return 0;
    }
    if (p[0] != uint8_t(dxl2::BackupOperation::restore) || backup_.empty()) return err(ErrorNumber::result_fail);
    table_->restore_eeprom(backup_);
    update_line_rate();
    return 0;
}

void Dxl2Servo::do_factory_reset(std::span<const uint8_t> p, bool broadcast, bool answers, Nanos t) {
    using T = Turn::Then;
    const uint8_t option = p.size() == 1 ? p[0] : 0;
    T then = T::nothing;
    if (option == uint8_t(dxl2::FactoryResetOption::all)) then = T::reset_all;
    else if (option == uint8_t(dxl2::FactoryResetOption::except_id)) then = T::reset_keep_id;
    else if (option == uint8_t(dxl2::FactoryResetOption::except_id_and_baud)) then = T::reset_keep_id_and_baud;
    // A broadcast reset of everything is not carried out (e-manual, Factory Reset: MX(2.0) and
    // X series firmware 42 and above), so that one packet cannot give every servo ID 1.
    if (broadcast && then == T::reset_all) return;
    const uint8_t e = then == T::nothing ? err(ErrorNumber::data_range) : 0;
    if (answers) reply(e, {}, t, then);
    else finish(then);
}

}  // namespace arm::sim
