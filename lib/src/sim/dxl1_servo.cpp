// The simulated Protocol 1.0 servo (dxl1_servo.hpp). Semantics from the ROBOTIS e-manual's
// Protocol 1.0 page and each model's page; addresses, defaults, access and ranges from the
// model's registry file, so that one implementation serves every 1.0 model.
#include "arm/sim/dxl1_servo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/registry/registry.hpp"

namespace arm::sim {
namespace {

using registry::Register;
using registry::ServoModel;

// Present Speed and Moving Speed (sign_bit10): bits 0-9 the magnitude, bit 10 set = CW.
constexpr int kMagnitudeMask = dxl::units::magnitude_mask;
constexpr int kDirectionBit = dxl::units::direction_bit;
constexpr std::uint8_t kRestTemperature = 32;  // °C, a servo at rest
constexpr std::uint8_t kFirmware = 0x18;       // the firmware version the simulated servos report
constexpr double kDegPerRev = 360.0;
constexpr double kSecondsPerMinute = 60.0;

// A partly received packet older than this is noise (a corrupted reply of another servo whose
// LEN byte grew): the parser starts over so that the next request is not swallowed.
constexpr Nanos kRxGapReset = 5'000'000;

std::uint16_t address_of(const ServoModel& m, std::string_view name) {
    const Register* r = m.find(name);
    if (!r) throw std::invalid_argument(fmt::format("{} has no register {}: not a Protocol 1.0 servo the simulator knows", m.name, name));
    return r->address;
}

double conversion(const ServoModel& m, std::string_view key) {
    const auto it = m.conversion.find(key);
    if (it == m.conversion.end())
        throw std::invalid_argument(fmt::format("{} has no conversion.{}", m.name, key));
    return it->second;
}

// Whether a write of `size` bytes at `address` writes the register at `reg`: a write of any byte
// of a register writes the register (the range check takes the value it leaves).
bool touches(const ServoModel& m, std::uint16_t address, std::size_t size, std::uint16_t reg) {
    return reg < address + size && address < reg + m.at(reg)->size;
}

}  // namespace

std::vector<std::uint8_t> dxl1_default_memory(const ServoModel& model, std::uint8_t id, std::uint8_t firmware) {
    std::vector<std::uint8_t> m(model.table_size(), 0);
    for (const Register& r : model.registers) {
        if (!r.default_value) continue;
        for (int i = 0; i < r.size; ++i) m[r.address + i] = static_cast<std::uint8_t>((*r.default_value >> (8 * i)) & 0xFF);
    }
    m[address_of(model, "firmware_version")] = firmware;
    m[address_of(model, "id")] = id;
    return m;
}

Dxl1Servo::Addresses Dxl1Servo::addresses_of(const ServoModel& m) {
    Addresses a{};
    a.id = address_of(m, "id");
    a.baud_rate = address_of(m, "baud_rate");
    a.return_delay_time = address_of(m, "return_delay_time");
    a.cw_angle_limit = address_of(m, "cw_angle_limit");
    a.ccw_angle_limit = address_of(m, "ccw_angle_limit");
    a.max_torque = address_of(m, "max_torque");
    a.status_return_level = address_of(m, "status_return_level");
    a.torque_enable = address_of(m, "torque_enable");
    a.goal_position = address_of(m, "goal_position");
    a.moving_speed = address_of(m, "moving_speed");
    a.torque_limit = address_of(m, "torque_limit");
    a.present_position = address_of(m, "present_position");
    a.present_speed = address_of(m, "present_speed");
    a.present_voltage = address_of(m, "present_voltage");
    a.present_temperature = address_of(m, "present_temperature");
    a.registered_instruction = address_of(m, "registered_instruction");
    a.moving = address_of(m, "moving");
    a.lock = address_of(m, "lock");
    a.firmware_version = address_of(m, "firmware_version");
    if (m.multi_turn) {
        a.multi_turn_offset = address_of(m, "multi_turn_offset");
        a.resolution_divider = address_of(m, "resolution_divider");
    }
    const auto ram = std::find_if(m.registers.begin(), m.registers.end(),
                                  [](const Register& r) { return r.area == registry::Area::ram; });
    a.ram_start = ram == m.registers.end() ? m.table_size() : ram->address;
    return a;
}

Dxl1Servo::Dxl1Servo(const ServoModel& model, std::uint8_t id, int position, int baud, bool honor_return_delay)
    : model_(&model), a_(addresses_of(model)), honor_return_delay_(honor_return_delay) {
    if (model.protocol != 1 || !(model.no_load_rpm > 0))
        throw std::invalid_argument(fmt::format("{} is not a Protocol 1.0 model with a no-load speed", model.name));
    // Joint mode: 0 .. the CCW angle limit's largest value over the position span (1023 over 300
    // deg, 4095 over 360); an MX's goal position register holds more, for its multi-turn mode.
    position_max_ = static_cast<int>(model.at(a_.ccw_angle_limit)->max);
    units_per_deg_ = position_max_ / conversion(model, "position_span_deg");
    // Wheel mode: the position wraps over a whole turn (an AX/RX's 1024 units hold its 300 deg
    // and the 60 deg dead band the potentiometer does not read; an MX's 4096 a whole turn).
    turn_units_ = conversion(model, "position_span_ticks");
    memory_ = dxl1_default_memory(model, id, kFirmware);
    if (const auto v = baud > 0 ? model.baud_value_for(baud) : std::nullopt) memory_[a_.baud_rate] = static_cast<std::uint8_t>(*v);
    position_ = std::clamp(position, 0, position_max_);
    power_on_state();
}

void Dxl1Servo::power_on_state() {
    set_reg(a_.goal_position, present_of(position_));
    // Supplied at the voltage its no-load speed is given for [0.1 V].
    memory_[a_.present_voltage] = static_cast<std::uint8_t>(std::lround(model_->no_load_volts * 10));
    memory_[a_.present_temperature] = kRestTemperature;
    update_motion_registers();
}

std::string Dxl1Servo::label() const { return fmt::format("{} id {}", model_->name, memory_[a_.id]); }

int Dxl1Servo::line_rate() const { return model_->baud_of(memory_[a_.baud_rate]).value_or(0); }

int Dxl1Servo::reg_in(const std::vector<std::uint8_t>& image, std::uint16_t address) const {
    const Register* r = model_->at(address);
    return r && r->size == 2 ? image[address] | (image[address + 1] << 8) : image[address];
}

int Dxl1Servo::reg(std::uint16_t address) const { return reg_in(memory_, address); }

void Dxl1Servo::set_reg(std::uint16_t address, int value) {
    memory_[address] = static_cast<std::uint8_t>(value & 0xFF);
    const Register* r = model_->at(address);
    if (r && r->size == 2) memory_[address + 1] = static_cast<std::uint8_t>((value >> 8) & 0xFF);
}

bool Dxl1Servo::wheel_mode(const std::vector<std::uint8_t>& image) const {
    return reg_in(image, a_.cw_angle_limit) == 0 && reg_in(image, a_.ccw_angle_limit) == 0;
}

bool Dxl1Servo::multi_turn_mode(const std::vector<std::uint8_t>& image) const {
    const auto& mt = model_->multi_turn;
    return mt && reg_in(image, a_.cw_angle_limit) == mt->angle_limits && reg_in(image, a_.ccw_angle_limit) == mt->angle_limits;
}

// Multi-turn mode: Present Position = Real Position / Resolution Divider + Multi-turn Offset
// (e-manual, control_table_resolution_divider.md); the goal is read the same way back.
double Dxl1Servo::goal_real() const { return real_of(static_cast<std::int16_t>(reg(a_.goal_position))); }

// Real Position = (Present Position - Multi-turn Offset) x Resolution Divider in multi-turn mode;
// joint and wheel mode read the real position as it is.
double Dxl1Servo::real_of(double present) const {
    if (!multi_turn_mode(memory_)) return present;
    const int offset = static_cast<std::int16_t>(reg(*a_.multi_turn_offset));
    return (present - offset) * memory_[*a_.resolution_divider];
}

double Dxl1Servo::present_real(double real) const {
    if (!multi_turn_mode(memory_)) return real;
    const int offset = static_cast<std::int16_t>(reg(*a_.multi_turn_offset));
    return real / memory_[*a_.resolution_divider] + offset;
}

int Dxl1Servo::present_of(double real) const {
    if (!multi_turn_mode(memory_)) return std::clamp(static_cast<int>(std::lround(real)), 0, position_max_);
    // The divider divides whole units (the e-manual's 2048 / 4 = 512): the integer quotient (the
    // offset is whole, so flooring after adding it is the same).
    const int present = static_cast<int>(std::floor(present_real(real)));
    const Register* r = model_->at(a_.present_position);
    return static_cast<int>(std::clamp<std::int64_t>(present, r->min, r->max));
}

double Dxl1Servo::present_exact() const { return present_real(position_); }

// A whole turn is position_span_ticks over position_span_deg in multi-turn mode (4,096 over 360
// deg on an MX); joint and wheel mode keep the joint range over its span.
double Dxl1Servo::units_per_deg() const {
    if (!multi_turn_mode(memory_)) return units_per_deg_;
    return turn_units_ / conversion(*model_, "position_span_deg");
}

double Dxl1Servo::max_speed_units_per_s() const { return model_->no_load_rpm * kDegPerRev / kSecondsPerMinute * units_per_deg_; }

double Dxl1Servo::speed_units_per_s() const {
    const int s = reg(a_.moving_speed) & kMagnitudeMask;
    // 0 = no speed control: the no-load speed, which no other value exceeds (e-manual, Moving Speed).
    const double rpm_per_unit = conversion(*model_, "velocity_rpm_per_unit");
    const double rpm = s == 0 ? model_->no_load_rpm : std::min(s * rpm_per_unit, model_->no_load_rpm);
    return rpm * kDegPerRev / kSecondsPerMinute * units_per_deg();
}

void Dxl1Servo::update_motion_registers() {
    const bool wheel = wheel_mode(memory_);
    const bool torque = memory_[a_.torque_enable] != 0;
    const double goal = goal_real();
    const bool moving = torque && (wheel ? (reg(a_.moving_speed) & kMagnitudeMask) != 0 : position_ != goal);
    set_reg(a_.present_position, present_of(position_));
    memory_[a_.moving] = moving ? 1 : 0;
    int speed = 0;
    if (moving) {
        const double rpm = speed_units_per_s() / units_per_deg() * kSecondsPerMinute / kDegPerRev;
        const int units = static_cast<int>(std::lround(rpm / conversion(*model_, "velocity_rpm_per_unit")));
        // Bit 10 set = turning CW, i.e. towards smaller positions.
        const bool cw = wheel ? (reg(a_.moving_speed) & kDirectionBit) != 0 : goal < position_;
        speed = std::min(units, kMagnitudeMask) | (cw ? kDirectionBit : 0);
    }
    set_reg(a_.present_speed, speed);
}

void Dxl1Servo::advance_to(Nanos t) {
    if (t <= time_) return;
    const double dt = static_cast<double>(t - time_) * 1e-9;
    time_ = t;
    if (memory_[a_.torque_enable]) {
        const double step = speed_units_per_s() * dt;
        if (wheel_mode(memory_)) {
            const int s = reg(a_.moving_speed);
            if (s & kMagnitudeMask) {
                position_ += (s & kDirectionBit) ? -step : step;
                position_ = std::fmod(std::fmod(position_, turn_units_) + turn_units_, turn_units_);
            }
        } else {
            const double goal = goal_real();
            const double diff = goal - position_;
            position_ = std::abs(diff) <= step ? goal : position_ + std::copysign(step, diff);
        }
    } else if (const std::optional<double> held = hand_position(hand_, t)) {
        // A limp servo goes where the hand takes it: the hand gives a Present Position, which
        // multi-turn mode reads through its offset and divider.
        position_ = real_of(*held);
    }
    update_motion_registers();
}

void Dxl1Servo::factory_reset() {
    // RESET restores the factory table, ID 1 and baud rate included (e-manual); the shaft stays.
    memory_ = dxl1_default_memory(*model_, 1, memory_[a_.firmware_version]);
    has_registered_ = false;
    power_on_state();
}

// The range error of the table: past its end, a byte of no register or of a read-only one, or a
// register left outside its range (the bytes not written as they are).
bool Dxl1Servo::refused_by_table(std::uint16_t address, std::span<const std::uint8_t> data) const {
    if (data.empty() || address + data.size() > memory_.size()) return true;
    std::vector<std::uint8_t> next = memory_;
    std::copy(data.begin(), data.end(), next.begin() + address);
    for (std::size_t at = address; at < address + data.size();) {
        const Register* r = model_->covering(static_cast<std::uint16_t>(at));
        if (!r || !r->writable()) return true;
        const auto v = registry::decode_value(*r, std::span(next).subspan(r->address, r->size));
        if (!v || *v < r->min || *v > r->max) return true;
        at = r->address + r->size;
    }
    return false;
}

// The checks of a write beyond the table's ranges, as the range error: the lock, and the moving
// speed's range in the mode the write leaves the servo in.
std::uint8_t Dxl1Servo::check_mode_and_lock(std::uint16_t address, std::span<const std::uint8_t> data) const {
    const auto covers = [&](std::uint16_t reg) { return touches(*model_, address, data.size(), reg); };
    // Lock 1: the EEPROM area stays as it is, and lock stays 1, until power-off (e-manual, Lock).
    if (locked_ && (address < a_.ram_start || (covers(a_.lock) && data[a_.lock - address] == 0)))
        return dxl::kErrRange;
    std::vector<std::uint8_t> next = memory_;
    std::copy(data.begin(), data.end(), next.begin() + address);
    // Moving speed: bit 10 is the direction in wheel mode (both angle limits 0), while joint mode
    // takes the magnitude bits only (e-manual, Moving Speed: 0 ~ 1,023 and 0 ~ 2,047).
    if (covers(a_.moving_speed) && !wheel_mode(next) && (reg_in(next, a_.moving_speed) & ~kMagnitudeMask))
        return dxl::kErrRange;
    if (covers(a_.goal_position)) return check_goal_in_mode(next);
    return 0;
}

// Goal Position's range in the mode the write leaves the servo in, as the range error: 0 ~ 4,095
// in joint mode (the angle limits' range, "the same as Goal Position"), -28,672 ~ 28,672 in
// multi-turn mode (e-manual, control_table_mx_goal_position.md); the register's own bounds are the
// widest of them. Wheel mode does not use the goal.
std::uint8_t Dxl1Servo::check_goal_in_mode(const std::vector<std::uint8_t>& next) const {
    if (wheel_mode(next)) return 0;
    const int goal = static_cast<std::int16_t>(reg_in(next, a_.goal_position));
    const auto& mt = model_->multi_turn;
    const bool multi = mt && reg_in(next, a_.cw_angle_limit) == mt->angle_limits &&
                       reg_in(next, a_.ccw_angle_limit) == mt->angle_limits;
    const std::int64_t lo = multi ? mt->goal_min : model_->at(a_.cw_angle_limit)->min;
    const std::int64_t hi = multi ? mt->goal_max : model_->at(a_.ccw_angle_limit)->max;
    return goal < lo || goal > hi ? dxl::kErrRange : 0;
}

std::uint8_t Dxl1Servo::apply_write(std::uint16_t address, std::span<const std::uint8_t> data) {
    if (refused_by_table(address, data)) return dxl::kErrRange;
    if (const std::uint8_t e = check_mode_and_lock(address, data)) return e;
    std::vector<std::uint8_t> next = memory_;
    std::copy(data.begin(), data.end(), next.begin() + address);
    const auto covers = [&](std::uint16_t reg) { return touches(*model_, address, data.size(), reg); };
    std::uint8_t error = 0;
    if (covers(a_.goal_position)) {
        const int goal = static_cast<std::int16_t>(reg_in(next, a_.goal_position));
        const int cw = reg_in(next, a_.cw_angle_limit), ccw = reg_in(next, a_.ccw_angle_limit);
        // Multi-turn mode has both limits at one value: they select the mode, they bound no goal.
        if (!wheel_mode(next) && !multi_turn_mode(next) && (goal < cw || goal > ccw)) {
            // Angle limit error: the goal is not taken; the rest of the write is.
            error |= dxl::kErrAngleLimit;
            std::copy_n(memory_.begin() + a_.goal_position, 2, next.begin() + a_.goal_position);
        } else {
            next[a_.torque_enable] = 1;  // writing a goal position switches the torque on
        }
    }
    if (covers(a_.max_torque) && !covers(a_.torque_limit)) {
        // Max torque is copied to the torque limit (at power-on, and when written).
        std::copy_n(next.begin() + a_.max_torque, 2, next.begin() + a_.torque_limit);
    }
    const bool was_multi_turn = multi_turn_mode(memory_);
    memory_ = std::move(next);
    // Out of multi-turn mode the shaft's angle is read within one turn again.
    if (was_multi_turn && !multi_turn_mode(memory_)) position_ = std::fmod(std::fmod(position_, turn_units_) + turn_units_, turn_units_);
    locked_ = locked_ || memory_[a_.lock] != 0;
    update_motion_registers();
    return error;
}

std::uint8_t Dxl1Servo::register_write(std::uint16_t address, std::span<const std::uint8_t> data) {
    if (refused_by_table(address, data)) return dxl::kErrRange;
    has_registered_ = true;
    registered_address_ = address;
    registered_data_.assign(data.begin(), data.end());
    memory_[a_.registered_instruction] = 1;
    return 0;
}

std::uint8_t Dxl1Servo::action() {
    if (!has_registered_) return dxl::kErrInstruction;  // ACTION without REG_WRITE
    has_registered_ = false;
    memory_[a_.registered_instruction] = 0;
    return apply_write(registered_address_, registered_data_);
}

std::uint8_t Dxl1Servo::read_into(std::span<const std::uint8_t> params, std::vector<std::uint8_t>& out) {
    const unsigned a = params[0], n = params[1];
    if (n == 0 || a + n > memory_.size()) return dxl::kErrRange;
    update_motion_registers();
    out.assign(memory_.begin() + a, memory_.begin() + a + n);
    return 0;
}

std::vector<std::uint8_t> Dxl1Servo::execute(std::span<const std::uint8_t> bytes, Nanos t) {
    (void)t;
    const dxl::ParseResult frame = dxl::parse_frame(bytes);
    const std::uint8_t my_id = memory_[a_.id];
    const dxl::PacketView& p = frame.packet;
    if (frame.status == dxl::ParseStatus::bad_checksum) {
        // Not executed; answered with the checksum bit when addressed to this servo.
        if (p.id != my_id || memory_[a_.status_return_level] == 0) return {};
        return dxl::status(my_id, dxl::kErrChecksum);
    }
    if (frame.status != dxl::ParseStatus::ok) return {};
    const bool broadcast = p.id == dxl::kBroadcastId;
    if (p.id != my_id && !broadcast) return {};

    const auto instr = dxl::instruction_from_byte(p.code);
    // The level in force when the packet arrived decides its status packet (a WRITE that lowers
    // the level is still answered), which is what a host that tracks the level predicts.
    const int level = memory_[a_.status_return_level];
    std::uint8_t error = 0;
    std::vector<std::uint8_t> params;
    bool reset_after = false;
    if (!instr || dxl::check_instruction(p) != dxl::ParseStatus::ok) {
        error |= dxl::kErrInstruction;
    } else {
        switch (*instr) {
            case dxl::Instruction::ping: break;
            case dxl::Instruction::read: error |= read_into(p.params, params); break;
            case dxl::Instruction::write: error |= apply_write(p.params[0], p.params.subspan(1)); break;
            case dxl::Instruction::reg_write: error |= register_write(p.params[0], p.params.subspan(1)); break;
            case dxl::Instruction::action: error |= action(); break;
            case dxl::Instruction::reset:
                // RESET rewrites the EEPROM area, which a lock keeps as it is.
                if (locked_) error |= dxl::kErrRange;
                else reset_after = true;
                break;
            case dxl::Instruction::sync_write: {
                const dxl::SyncWriteView v = dxl::sync_write_view(p);
                for (size_t i = 0; i < v.count; ++i)
                    if (v.id(i) == my_id) apply_write(v.address, v.data(i));
                break;
            }
            case dxl::Instruction::bulk_read:
                if (!model_->bulk_read) error |= dxl::kErrInstruction;
                else return bulk_read(dxl::bulk_read_view(p), t);
                break;
        }
    }
    // Status return level: 0 answers PING only, 1 also READ, 2 everything; broadcast never.
    const bool answer = !broadcast && (instr == dxl::Instruction::ping ||
                                       (instr == dxl::Instruction::read && level >= 1) || level >= 2);
    std::vector<std::uint8_t> reply;
    if (answer) reply = dxl::status(my_id, error, params);
    if (reset_after) factory_reset();
    return reply;
}

// BULK_READ (e-manual, docs/en/dxl/protocol1.md, Bulk Read): only an id's first entry is
// processed; the servos answer in the order of the request, each once the status packet of the
// servo before it has gone out. A servo whose status return level is 0 answers no read.
std::vector<std::uint8_t> Dxl1Servo::bulk_read(const dxl::BulkReadView& v, Nanos t) {
    const std::uint8_t my_id = memory_[a_.id];
    std::vector<dxl::BulkReadEntry> order;  // each id's first entry, in request order
    for (std::size_t i = 0; i < v.count; ++i) {
        const dxl::BulkReadEntry e = v.entry(i);
        if (std::none_of(order.begin(), order.end(), [&](const dxl::BulkReadEntry& o) { return o.id == e.id; }))
            order.push_back(e);
    }
    const auto me = std::find_if(order.begin(), order.end(), [&](const dxl::BulkReadEntry& o) { return o.id == my_id; });
    if (me == order.end() || memory_[a_.status_return_level] == 0) return {};
    std::vector<std::uint8_t> params;
    const std::uint8_t what[] = {me->address, me->length};
    const std::uint8_t error = read_into(what, params);
    std::vector<std::uint8_t> reply = dxl::status(my_id, error, params);
    if (me == order.begin()) return reply;
    // Given up when the one before does not answer within every earlier status's wire time plus
    // the longest return delay each: the next request must not be taken for that status.
    Nanos wait = 0;
    const int bps = std::max(line_rate(), 1);
    for (auto it = order.begin(); it != me; ++it)
        wait += static_cast<Nanos>((dxl::kMinPacketSize + it->length) * 10.0 * 1e9 / bps +
                                   registry::longest_return_delay_us() * 1e3);
    const auto before = std::prev(me);
    pending_bulk_ = PendingBulk{std::move(reply), before->id, before->length, t + wait + kRxGapReset};
    return {};
}

// A whole packet heard on the line while a BULK_READ status waits: the status of the servo
// listed before this one (its id, with as many parameters as it reads) lets this one go.
void Dxl1Servo::hear_other_status(const dxl::PacketView& p, Nanos t) {
    if (!pending_bulk_) return;
    if (t > pending_bulk_->until) {
        pending_bulk_.reset();
        return;
    }
    if (p.id != pending_bulk_->after_id || p.params.size() != pending_bulk_->after_params) return;
    replies_.push_back({std::move(pending_bulk_->bytes), t});
    pending_bulk_.reset();
}

Nanos Dxl1Servo::return_delay() const {
    if (!honor_return_delay_) return 0;
    return Nanos(registry::return_delay_us(*model_, memory_[a_.return_delay_time]).value_or(0) * 1'000);
}

void Dxl1Servo::on_byte(std::uint8_t byte, Nanos t) {
    if (!rx_.empty() && t - last_byte_ > kRxGapReset) rx_.clear();
    last_byte_ = t;
    rx_.push_back(byte);
    for (;;) {
        if (rx_.empty()) return;
        const dxl::ParseResult r = dxl::parse_frame(rx_);
        if (r.status == dxl::ParseStatus::need_more) return;
        if (r.status == dxl::ParseStatus::ok || r.status == dxl::ParseStatus::bad_checksum) {
            const size_t n = r.packet.bytes.size();
            if (r.status == dxl::ParseStatus::ok) hear_other_status(r.packet, t);
            std::vector<std::uint8_t> reply = execute(std::span(rx_).first(n), t);
            rx_.erase(rx_.begin(), rx_.begin() + static_cast<long>(n));
            // Return delay time after the request's last byte.
            if (!reply.empty()) replies_.push_back({std::move(reply), t + return_delay()});
            continue;
        }
        rx_.erase(rx_.begin());  // not a packet start: resynchronise one byte on
    }
}

std::vector<std::uint8_t> Dxl1Servo::take_tx(Nanos t) {
    if (replies_.empty() || t < replies_.front().at) return {};
    std::vector<std::uint8_t> out = std::move(replies_.front().bytes);
    replies_.pop_front();
    return out;
}

}  // namespace arm::sim
