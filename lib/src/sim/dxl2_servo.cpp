// A simulated Protocol 2.0 servo (dxl2_servo.hpp): receiving, the replies and their turns, time.
// The instructions themselves are in dxl2_servo_instructions.cpp.
#include "arm/sim/dxl2_servo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "sim/dxl2_motion.hpp"
#include "sim/dxl2_table.hpp"

namespace arm::sim {
namespace {

// A partly received packet older than this is noise (a corrupted reply whose LEN grew, or a
// combined fast-read reply a missing servo never finished): the parser starts over so that the
// next request is not swallowed [ns].
constexpr Nanos kRxGapReset = 5'000'000;
// The motion is integrated in steps of at most this [ns]: 1 ms, the X series' Realtime Tick.
constexpr Nanos kStepNs = 1'000'000;
// A shaft at rest in the simulator: the temperature it reads [deg C].
constexpr int kRestTemperatureC = 30;

// Whether `heard` can be the start of a combined fast-read reply: the header, the broadcast id,
// any LEN, the status instruction.
bool starts_fast_reply(const std::vector<uint8_t>& heard) {
    constexpr size_t kIdAt = 4, kInstructionAt = 7;
    for (size_t i = 0; i < heard.size() && i <= kInstructionAt; ++i) {
        if (i < dxl2::kHeader.size() && heard[i] != dxl2::kHeader[i]) return false;
        if (i == kIdAt && heard[i] != dxl2::kBroadcastId) return false;
        if (i == kInstructionAt && heard[i] != static_cast<uint8_t>(dxl2::Instruction::status)) return false;
    }
    return true;
}

}  // namespace

Dxl2Servo::Dxl2Servo(const registry::ServoModel& model, uint8_t id, int baud, int position, bool honor_return_delay)
    : model_(&model),
      table_(std::make_unique<dxl2sim::ControlTable>(model)),
      shaft_(std::make_unique<dxl2sim::Shaft>()),
      honor_return_delay_(honor_return_delay) {
    table_->set("id", id);
    if (const auto v = baud > 0 ? model.baud_value_for(baud) : std::nullopt) table_->set("baud_rate", *v);
    // The supply in the middle of the voltage limits, which every model's pages allow.
    table_->set("present_input_voltage", (table_->get("min_voltage_limit") + table_->get("max_voltage_limit")) / 2);
    const registry::Register* t = model.find("present_temperature");
    table_->set("present_temperature", t ? std::llround(kRestTemperatureC / registry::physical_value(model, *t, 1).value_or(1)) : 0);
    shaft_->position = position;
    table_->set("goal_position", position);
    dxl2sim::publish_shaft(*table_, *shaft_);
    update_line_rate();
}

Dxl2Servo::~Dxl2Servo() = default;

std::string Dxl2Servo::label() const { return fmt::format("{} id {}", model_->name, table_->get("id")); }

std::vector<int> Dxl2Servo::ids() const { return {static_cast<int>(table_->get("id"))}; }

int64_t Dxl2Servo::value(std::string_view name) const { return table_->get(name); }

void Dxl2Servo::update_line_rate() {
    line_rate_ = model_->baud_of(table_->get("baud_rate")).value_or(0);
}

void Dxl2Servo::raise_hardware_error(uint8_t bits) {
    table_->set("hardware_error_status", table_->get("hardware_error_status") | bits);
    // Shutdown (63): the errors it names clear Torque Enable (_includes/en/dxl/control_table_shutdown.md).
    if (bits & table_->get("shutdown")) table_->set("torque_enable", 0);
}

void Dxl2Servo::raise_hardware_error_at(uint8_t bits, Nanos at) { pending_faults_.push_back({at, bits}); }

bool Dxl2Servo::set_sensor(std::string_view name, int64_t raw) {
    if (!table_->has(name)) return false;
    table_->set(name, raw);
    return true;
}

uint8_t Dxl2Servo::status_error(uint8_t error) const {
    return table_->get("hardware_error_status") != 0 ? static_cast<uint8_t>(error | dxl2::kAlertBit) : error;
}

Nanos Dxl2Servo::return_delay() const {
    // Return Delay Time (9), in the register's unit (2 us: _includes/en/dxl/control_table_return_delay_time.md).
    if (!honor_return_delay_) return 0;
    return Nanos(registry::return_delay_us(*model_, table_->get("return_delay_time")).value_or(0) * 1'000);
}

void Dxl2Servo::advance_to(Nanos t) {
    while (time_ < t) {
        const Nanos step = std::min(kStepNs, t - time_);
        const dxl2sim::Shaft before = *shaft_;
        dxl2sim::step_shaft(*table_, *shaft_, double(step) * 1e-9);
        time_ += step;
        // A shaft that one step leaves where it was stays there until the next request: the
        // rest of the interval needs no steps (a long idle gap costs one).
        if (shaft_->position == before.position && shaft_->velocity == 0 && !shaft_->profile_ongoing) time_ = t;
    }
    // A limp servo goes where the hand takes it (step_shaft leaves a shaft without torque alone).
    if (table_->get("torque_enable") == 0)
        if (const std::optional<double> held = hand_position(hand_, t)) {
            shaft_->position = *held;
            dxl2sim::publish_shaft(*table_, *shaft_);
        }
    std::erase_if(pending_faults_, [&](const PendingFault& f) {
        if (f.at > t) return false;
        raise_hardware_error(f.bits);
        return true;
    });
    // Realtime Tick (120): milliseconds, wrapping at 32,767.
    table_->set("realtime_tick", (time_ / 1'000'000) % 32768);
}

void Dxl2Servo::queue(Turn turn) { turns_.push_back(std::move(turn)); }

void Dxl2Servo::reply(uint8_t error, std::span<const uint8_t> data, Nanos t, Turn::Then then) {
    Turn turn;
    turn.at = t + return_delay();
    turn.bytes = dxl2::status(static_cast<uint8_t>(table_->get("id")), status_error(error), data);
    turn.then = then;
    queue(std::move(turn));
}

void Dxl2Servo::hear_status(uint8_t id, Nanos t) {
    for (Turn& turn : turns_)
        if (turn.kind == Turn::Kind::after_status && turn.previous_id == id) {
            turn.kind = Turn::Kind::at_time;
            turn.at = t + return_delay();
        }
}

void Dxl2Servo::hear_byte(Nanos t) {
    for (Turn& turn : turns_)
        if (turn.kind == Turn::Kind::after_bytes && heard_.size() >= turn.previous_bytes) {
            // The slot follows the one before it at once: the combined reply is one packet.
            turn.kind = Turn::Kind::at_time;
            turn.at = t;
        }
}

void Dxl2Servo::resync_on_header() {
    // FF FF FD 00 after a pause, inside the packet being received, is the header of the next
    // request: what came before it was a packet cut short (a combined fast-read reply that a
    // servo never finished). A pause, because a combined reply is not byte-stuffed (e-manual,
    // protocol2.md, Fast Sync Read) and may hold those bytes, but its slots follow each other at
    // once, while the host sends its next request only after its reply timeout.
    constexpr size_t kHeaderSize = 4, kLenEnd = 7;
    if (rx_.size() <= kHeaderSize || since_pause_ != kHeaderSize ||
        !std::equal(dxl2::kHeader.begin(), dxl2::kHeader.end(), rx_.end() - kHeaderSize))
        return;
    // A packet whose whole LEN has come is parsed whole, bad CRC or not.
    if (rx_.size() >= kLenEnd && rx_.size() >= kLenEnd + (rx_[5] | (rx_[6] << 8))) return;
    rx_.erase(rx_.begin(), rx_.end() - kHeaderSize);
}

void Dxl2Servo::on_byte(uint8_t byte, Nanos t) {
    if (!rx_.empty() && t - last_byte_ > kRxGapReset) rx_.clear();
    // A byte more than two byte times after the one before it follows a pause on the line.
    const Nanos byte_ns = line_rate_ > 0 ? 10'000'000'000 / line_rate_ : 0;
    since_pause_ = t - last_byte_ > 2 * byte_ns ? 1 : since_pause_ + 1;
    last_byte_ = t;
    // Only a servo waiting for its slot of a combined fast-read reply keeps what it hears (the
    // running CRC covers it), so that traffic that never ends a request cannot grow it.
    if (std::any_of(turns_.begin(), turns_.end(), [](const Turn& turn) { return turn.kind == Turn::Kind::after_bytes; })) {
        heard_.push_back(byte);
        // What it counts is the combined reply, FF FF FD 00 FE LEN LEN 55 ...: bytes that do not
        // start one (the host's next request, a retry) start the count over.
        if (!starts_fast_reply(heard_)) heard_.clear();
        hear_byte(t);
    }
    rx_.push_back(byte);
    resync_on_header();
    for (;;) {
        if (rx_.empty()) return;
        const dxl2::ParseResult r = dxl2::parse_packet(rx_);
        if (r.status == dxl2::ParseStatus::incomplete) return;
        if (r.status == dxl2::ParseStatus::no_header || r.status == dxl2::ParseStatus::bad_length) {
            rx_.erase(rx_.begin());  // not a packet start: resynchronise one byte on
            continue;
        }
        const size_t n = r.frame.size;
        if (r.frame.is_status()) {
            if (r.status == dxl2::ParseStatus::ok) hear_status(r.frame.id, t);
        } else {
            execute(std::span(rx_).first(n), t);
        }
        rx_.erase(rx_.begin(), rx_.begin() + static_cast<long>(n));
    }
}

std::vector<uint8_t> Dxl2Servo::fast_slot_bytes(const Turn& turn) const {
    std::vector<uint8_t> out;
    if (turn.first) {
        out.assign(dxl2::kHeader.begin(), dxl2::kHeader.end());
        out.push_back(dxl2::kBroadcastId);
        out.push_back(static_cast<uint8_t>(turn.length & 0xFF));
        out.push_back(static_cast<uint8_t>(turn.length >> 8));
        out.push_back(static_cast<uint8_t>(dxl2::Instruction::status));
    } else {
        // The running CRC covers the whole reply so far, the other servos' slots as heard.
        out.assign(heard_.begin(), heard_.begin() + static_cast<long>(turn.previous_bytes));
    }
    const size_t own = out.size();
    out.insert(out.end(), turn.bytes.begin(), turn.bytes.end());
    const uint16_t crc = dxl2::crc16(out);
    out.push_back(static_cast<uint8_t>(crc & 0xFF));
    out.push_back(static_cast<uint8_t>(crc >> 8));
    if (!turn.first) out.erase(out.begin(), out.begin() + static_cast<long>(own));
    return out;
}

std::vector<uint8_t> Dxl2Servo::take_tx(Nanos t) {
    if (turns_.empty() || turns_.front().kind != Turn::Kind::at_time || t < turns_.front().at) return {};
    Turn turn = std::move(turns_.front());
    turns_.pop_front();
    // A later slot whose reply so far is no longer all heard (a new request came) is not sent.
    if (turn.fast && !turn.first && heard_.size() < turn.previous_bytes) return {};
    std::vector<uint8_t> out = turn.fast ? fast_slot_bytes(turn) : std::move(turn.bytes);
    // A servo does not hear its own bytes on the line, but its slot is part of the combined
    // reply that the other servos' bytes continue: its parser takes the slot too, so that the
    // reply parses whole instead of its LEN swallowing the next request as the reply's rest.
    if (turn.fast) rx_.insert(rx_.end(), out.begin(), out.end());
    finish(turn.then);
    return out;
}

void Dxl2Servo::finish(Turn::Then then) {
    using T = Turn::Then;
    switch (then) {
        case T::nothing: break;
        case T::reboot:
            table_->reset_ram();
            shaft_->velocity = 0;
            table_->set("goal_position", std::llround(shaft_->position));
            registered_ = false;
            break;
        case T::reset_all: table_->reset_to_defaults(dxl2sim::ResetKeeps::nothing); break;
        case T::reset_keep_id: table_->reset_to_defaults(dxl2sim::ResetKeeps::id); break;
        case T::reset_keep_id_and_baud: table_->reset_to_defaults(dxl2sim::ResetKeeps::id_and_baud); break;
    }
    if (then != T::nothing) dxl2sim::publish_shaft(*table_, *shaft_);
    // A new baud rate takes effect once the status of its write is on the line.
    update_line_rate();
}

Nanos Dxl2Servo::next_event() const {
    // Only the first reply can go next (they leave in order); the shaft needs no events of its
    // own, since the bus advances every device before it hands one a byte.
    if (turns_.empty() || turns_.front().kind != Turn::Kind::at_time) return kNever;
    return turns_.front().at;
}

}  // namespace arm::sim
