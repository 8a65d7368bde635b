// The simulated RX-64 servo (sim.hpp, Rx64Servo). Semantics from the ROBOTIS e-manual (RX-64,
// Protocol 1.0): addresses, defaults, access and ranges come from the control table
// (control_table.hpp), which reads them from data/servos/RX-64.toml.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "arm/protocol/dxl.hpp"
#include "arm/sim/rx64.hpp"

namespace arm::sim {
namespace {

// Register addresses the servo's own behaviour uses, by their control-table names.
namespace a = dxl::addr;
constexpr std::uint8_t kId = a::id, kBaud = a::baud_rate, kReturnDelay = a::return_delay_time,
                       kCwLimit = a::cw_angle_limit, kCcwLimit = a::ccw_angle_limit,
                       kMaxTorque = a::max_torque, kStatusReturn = a::status_return_level,
                       kTorqueEnable = a::torque_enable, kGoal = a::goal_position,
                       kMovingSpeed = a::moving_speed, kTorqueLimit = a::torque_limit,
                       kPresentPosition = a::present_position, kPresentSpeed = a::present_speed,
                       kPresentVoltage = a::present_voltage,
                       kPresentTemperature = a::present_temperature, kRegistered = a::registered_instruction,
                       kMoving = a::moving, kLock = a::lock, kFirmware = a::firmware_version;
constexpr std::uint8_t kEepromEnd = a::ram_start;
namespace u = dxl::units;

constexpr std::uint8_t kSupplyVoltage = 180;  // 0.1 V units: 18.0 V (thesis Table 2.1)
constexpr std::uint8_t kRestTemperature = 32;  // °C, a servo at rest

// RX-64 at 18 V: 0.157 s per 60° no-load (thesis Table 2.1) = 63.7 rpm.
constexpr double kMaxRpm = 60.0 / 0.157 / 6.0;
constexpr double kRpmPerSpeedUnit = u::rpm_per_speed_unit;
constexpr double kUnitsPerDeg = double(u::position_max) / u::position_range_deg;

// A partly received packet older than this is noise (a corrupted reply of another servo whose
// LEN byte grew): the parser starts over so that the next request is not swallowed.
constexpr Nanos kRxGapReset = 5'000'000;

// Whether a write of `size` bytes at `address` writes the register at `reg`: a write of any byte
// of a register writes the register (check_write checks the value it leaves, the other byte as
// it was).
bool touches(std::uint8_t address, std::size_t size, std::uint8_t reg) {
    return reg < address + size && address < reg + dxl::register_at(reg)->size;
}

// A write the table refuses (the range error): outside the table, read-only, or out of range on
// the value it leaves.
bool refused_by_table(std::uint8_t address, std::span<const std::uint8_t> data,
                      const std::array<std::uint8_t, dxl::kRx64TableSize>& memory) {
    return address + data.size() > dxl::kRx64TableSize ||
           dxl::check_write(address, data, dxl::known_image(memory)).has_value();
}

}  // namespace

double Rx64Servo::max_speed_units_per_s() { return kMaxRpm * 6.0 * kUnitsPerDeg; }

Rx64Servo::Rx64Servo(std::uint8_t id, int position, int baud, bool honor_return_delay)
    : honor_return_delay_(honor_return_delay) {
    memory_ = dxl::rx64_default_memory(id);
    if (baud > 0) {
        const long v = std::lround(double(u::baud_clock) / baud) - 1;
        const dxl::Register& r = *dxl::register_at(kBaud);
        if (v >= r.min && v <= r.max) memory_[kBaud] = static_cast<std::uint8_t>(v);
    }
    position_ = std::clamp(position, 0, u::position_max);
    set_reg(kGoal, static_cast<int>(position_));
    memory_[kPresentVoltage] = kSupplyVoltage;
    memory_[kPresentTemperature] = kRestTemperature;
    update_motion_registers();
}

std::string Rx64Servo::label() const { return fmt::format("RX-64 id {}", memory_[kId]); }

int Rx64Servo::line_rate() const { return u::baud_clock / (memory_[kBaud] + 1); }

int Rx64Servo::reg(std::uint8_t a) const {
    const dxl::Register* r = dxl::register_at(a);
    if (r && r->size == 2) return memory_[a] | (memory_[a + 1] << 8);
    return memory_[a];
}

void Rx64Servo::set_reg(std::uint8_t a, int value) {
    memory_[a] = static_cast<std::uint8_t>(value & 0xFF);
    const dxl::Register* r = dxl::register_at(a);
    if (r && r->size == 2) memory_[a + 1] = static_cast<std::uint8_t>((value >> 8) & 0xFF);
}

double Rx64Servo::speed_units_per_s() const {
    const int s = reg(kMovingSpeed) & u::magnitude_mask;
    // 0 = no speed control: the motor's full speed at the supply voltage.
    const double rpm = s == 0 ? kMaxRpm : std::min(s * kRpmPerSpeedUnit, kMaxRpm);
    return rpm * 6.0 * kUnitsPerDeg;
}

void Rx64Servo::update_motion_registers() {
    const bool wheel = reg(kCwLimit) == 0 && reg(kCcwLimit) == 0;
    const bool torque = memory_[kTorqueEnable] != 0;
    const int goal = reg(kGoal);
    const bool moving = torque && (wheel ? (reg(kMovingSpeed) & u::magnitude_mask) != 0 : position_ != goal);
    set_reg(kPresentPosition, std::clamp(static_cast<int>(std::lround(position_)), 0, u::position_max));
    memory_[kMoving] = moving ? 1 : 0;
    int speed = 0;
    if (moving) {
        const int units = static_cast<int>(std::lround(speed_units_per_s() / (6.0 * kUnitsPerDeg) / kRpmPerSpeedUnit));
        // Bit 10 set = turning CW, i.e. towards smaller positions.
        const bool cw = wheel ? (reg(kMovingSpeed) & u::direction_bit) != 0 : goal < position_;
        speed = std::min(units, u::magnitude_mask) | (cw ? u::direction_bit : 0);
    }
    set_reg(kPresentSpeed, speed);
}

void Rx64Servo::advance_to(Nanos t) {
    if (t <= time_) return;
    const double dt = static_cast<double>(t - time_) * 1e-9;
    time_ = t;
    if (memory_[kTorqueEnable]) {
        const bool wheel = reg(kCwLimit) == 0 && reg(kCcwLimit) == 0;
        const double step = speed_units_per_s() * dt;
        if (wheel) {
            // Endless turn: the position wraps over the 1024 units of a turn (its 300° plus the
            // 60° dead band the potentiometer does not read).
            const int s = reg(kMovingSpeed);
            if (s & u::magnitude_mask) {
                position_ += (s & u::direction_bit) ? -step : step;
                position_ = std::fmod(std::fmod(position_, 1024.0) + 1024.0, 1024.0);
            }
        } else {
            const double goal = reg(kGoal);
            const double diff = goal - position_;
            position_ = std::abs(diff) <= step ? goal : position_ + std::copysign(step, diff);
        }
    }
    update_motion_registers();
}

void Rx64Servo::factory_reset() {
    // RESET restores the factory table, ID 1 and baud rate included (e-manual); the shaft stays.
    memory_ = dxl::rx64_default_memory(1, memory_[kFirmware]);
    set_reg(kGoal, static_cast<int>(std::lround(position_)));
    memory_[kPresentVoltage] = kSupplyVoltage;
    memory_[kPresentTemperature] = kRestTemperature;
    has_registered_ = false;
    update_motion_registers();
}

// The checks of a write beyond the table's ranges (check_write), as the range error: the lock,
// and the moving speed's range in the mode the write leaves the servo in.
std::uint8_t Rx64Servo::check_mode_and_lock(std::uint8_t address, std::span<const std::uint8_t> data) const {
    const auto covers = [&](std::uint8_t a) { return touches(address, data.size(), a); };
    // Lock 1: the EEPROM area stays as it is, and lock stays 1, until power-off (e-manual, Lock).
    if (locked_ && (address < kEepromEnd || (covers(kLock) && data[kLock - address] == 0)))
        return dxl::kErrRange;
    std::array<std::uint8_t, dxl::kRx64TableSize> next = memory_;
    std::copy(data.begin(), data.end(), next.begin() + address);
    const auto word = [&](std::uint8_t a) { return next[a] | (next[a + 1] << 8); };
    // Moving speed: bit 10 is the direction in wheel mode (both angle limits 0), while joint mode
    // takes the magnitude bits only (e-manual, Moving Speed: 0 ~ 1,023 and 0 ~ 2,047).
    const bool wheel = word(kCwLimit) == 0 && word(kCcwLimit) == 0;
    if (covers(kMovingSpeed) && !wheel && (word(kMovingSpeed) & ~u::magnitude_mask)) return dxl::kErrRange;
    return 0;
}

std::uint8_t Rx64Servo::apply_write(std::uint8_t address, std::span<const std::uint8_t> data) {
    if (refused_by_table(address, data, memory_)) return dxl::kErrRange;
    if (const std::uint8_t e = check_mode_and_lock(address, data)) return e;
    std::array<std::uint8_t, dxl::kRx64TableSize> next = memory_;
    std::copy(data.begin(), data.end(), next.begin() + address);
    const auto covers = [&](std::uint8_t a) { return touches(address, data.size(), a); };
    std::uint8_t error = 0;
    if (covers(kGoal)) {
        const int goal = next[kGoal] | (next[kGoal + 1] << 8);
        const int cw = next[kCwLimit] | (next[kCwLimit + 1] << 8);
        const int ccw = next[kCcwLimit] | (next[kCcwLimit + 1] << 8);
        const bool wheel = cw == 0 && ccw == 0;
        if (!wheel && (goal < cw || goal > ccw)) {
            // Angle limit error: the goal is not taken; the rest of the write is.
            error |= dxl::kErrAngleLimit;
            next[kGoal] = memory_[kGoal];
            next[kGoal + 1] = memory_[kGoal + 1];
        } else {
            next[kTorqueEnable] = 1;  // writing a goal position switches the torque on
        }
    }
    if (covers(kMaxTorque) && !covers(kTorqueLimit)) {
        // Max torque is copied to the torque limit (at power-on, and when written).
        next[kTorqueLimit] = next[kMaxTorque];
        next[kTorqueLimit + 1] = next[kMaxTorque + 1];
    }
    memory_ = next;
    locked_ = locked_ || memory_[kLock] != 0;
    update_motion_registers();
    return error;
}

std::uint8_t Rx64Servo::register_write(std::uint8_t address, std::span<const std::uint8_t> data) {
    if (refused_by_table(address, data, memory_)) return dxl::kErrRange;
    has_registered_ = true;
    registered_address_ = address;
    registered_data_.assign(data.begin(), data.end());
    memory_[kRegistered] = 1;
    return 0;
}

std::uint8_t Rx64Servo::action() {
    if (!has_registered_) return dxl::kErrInstruction;  // ACTION without REG_WRITE
    has_registered_ = false;
    memory_[kRegistered] = 0;
    return apply_write(registered_address_, registered_data_);
}

std::vector<std::uint8_t> Rx64Servo::execute(std::span<const std::uint8_t> bytes, Nanos t) {
    const dxl::ParseResult frame = dxl::parse_frame(bytes);
    const std::uint8_t my_id = memory_[kId];
    const dxl::PacketView& p = frame.packet;
    if (frame.status == dxl::ParseStatus::bad_checksum) {
        // Not executed; answered with the checksum bit when addressed to this servo.
        if (p.id != my_id || memory_[kStatusReturn] == 0) return {};
        return dxl::status(my_id, dxl::kErrChecksum);
    }
    if (frame.status != dxl::ParseStatus::ok) return {};
    const bool broadcast = p.id == dxl::kBroadcastId;
    if (p.id != my_id && !broadcast) return {};

    const auto instr = dxl::instruction_from_byte(p.code);
    // The level in force when the packet arrived decides its status packet (a WRITE that lowers
    // the level is still answered), which is what a host that tracks the level predicts.
    const int level = memory_[kStatusReturn];
    std::uint8_t error = 0;
    std::vector<std::uint8_t> params;
    bool reset_after = false;
    if (!instr || !dxl::rx64_supports(*instr) || dxl::check_instruction(p) != dxl::ParseStatus::ok) {
        error |= dxl::kErrInstruction;
    } else {
        switch (*instr) {
            case dxl::Instruction::ping: break;
            case dxl::Instruction::read: {
                const unsigned a = p.params[0], n = p.params[1];
                if (n == 0 || a + n > dxl::kRx64TableSize) {
                    error |= dxl::kErrRange;
                } else {
                    update_motion_registers();
                    params.assign(memory_.begin() + a, memory_.begin() + a + n);
                }
                break;
            }
            case dxl::Instruction::write:
                error |= apply_write(p.params[0], p.params.subspan(1));
                break;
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
            case dxl::Instruction::bulk_read: error |= dxl::kErrInstruction; break;
        }
    }
    // Status return level: 0 answers PING only, 1 also READ, 2 everything; broadcast never.
    const bool answer = !broadcast && (instr == dxl::Instruction::ping ||
                                       (instr == dxl::Instruction::read && level >= 1) || level >= 2);
    std::vector<std::uint8_t> reply;
    if (answer) reply = dxl::status(my_id, error, params);
    if (reset_after) factory_reset();
    (void)t;
    return reply;
}

void Rx64Servo::on_byte(std::uint8_t byte, Nanos t) {
    if (!rx_.empty() && t - last_byte_ > kRxGapReset) rx_.clear();
    last_byte_ = t;
    rx_.push_back(byte);
    for (;;) {
        if (rx_.empty()) return;
        const dxl::ParseResult r = dxl::parse_frame(rx_);
        if (r.status == dxl::ParseStatus::need_more) return;
        if (r.status == dxl::ParseStatus::ok || r.status == dxl::ParseStatus::bad_checksum) {
            const size_t n = r.packet.bytes.size();
            std::vector<std::uint8_t> reply = execute(std::span(rx_).first(n), t);
            rx_.erase(rx_.begin(), rx_.begin() + static_cast<long>(n));
            if (!reply.empty()) {
                // Return delay time: 2 µs per unit after the request's last byte.
                const Nanos delay = honor_return_delay_ ? Nanos(memory_[kReturnDelay]) * u::delay_us_per_unit * 1000 : 0;
                replies_.push_back({std::move(reply), t + delay});
            }
            continue;
        }
        rx_.erase(rx_.begin());  // not a packet start: resynchronise one byte on
    }
}

std::vector<std::uint8_t> Rx64Servo::take_tx(Nanos t) {
    if (replies_.empty() || t < replies_.front().at) return {};
    std::vector<std::uint8_t> out = std::move(replies_.front().bytes);
    replies_.pop_front();
    return out;
}

}  // namespace arm::sim
