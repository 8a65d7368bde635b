// The safety property of arm-send's request guard (request_guard.hpp), for the fuzz target
// fuzz_safety and the fixed-seed run under CTest (safety_property_main.cpp):
//
//   for any sequence of packets of any instruction, each packet is either refused by the guard,
//   or, sent to the simulated ai-arm (through the bus master, as arm-send sends it) and followed
//   by the guard as arm-send follows it, leaves every servo at its id, every joint's goal and
//   position inside the joint's limits, and the two servos of every tandem pair with goals and
//   positions that agree, at every moment while they move.
//
// Packets are built from the input bytes: an instruction (PING, READ, WRITE, REG_WRITE, ACTION,
// RESET, SYNC_WRITE, BULK_READ, or an undefined code), an id (mostly the arm's, or broadcast, or
// any), addresses biased towards the registers that move the arm, and data of 1 to 4 bytes.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "arm/base/units.hpp"
#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/request_checks.hpp"
#include "arm/protocol/request_guard.hpp"
#include "arm/sim/model_bus.hpp"
#include "arm/sim/rx64.hpp"
#include "arm/simhost/sim_port.hpp"
#include "arm/transport/bus_master.hpp"

namespace arm::safety_test {

using Bytes = std::vector<uint8_t>;

//! The input bytes, read one at a time; 0 once they run out.
class ByteSource {
public:
    explicit ByteSource(std::span<const uint8_t> bytes) : bytes_(bytes) {}
    uint8_t next() { return pos_ < bytes_.size() ? bytes_[pos_++] : 0; }
    bool done() const { return pos_ >= bytes_.size(); }

private:
    std::span<const uint8_t> bytes_;
    size_t pos_ = 0;
};

// Addresses that move the arm, or change how it moves, and their neighbours' bytes.
inline constexpr uint8_t kInteresting[] = {
    dxl::addr::id, dxl::addr::baud_rate, dxl::addr::cw_angle_limit, dxl::addr::cw_angle_limit + 1,
    dxl::addr::ccw_angle_limit, dxl::addr::ccw_angle_limit + 1, dxl::addr::max_torque,
    dxl::addr::torque_enable, dxl::addr::goal_position, dxl::addr::goal_position + 1,
    dxl::addr::moving_speed, dxl::addr::moving_speed + 1, dxl::addr::torque_limit, dxl::addr::lock,
    dxl::addr::status_return_level};

inline uint8_t pick_id(ByteSource& in) {
    const uint8_t b = in.next();
    if (b < 200) return uint8_t(1 + b % 7);  // the arm's servos 1..7
    if (b < 230) return dxl::kBroadcastId;
    return uint8_t(b % dxl::kBroadcastId);  // any other id
}

inline uint8_t pick_address(ByteSource& in) {
    const uint8_t b = in.next();
    if (b < 160) return kInteresting[b % std::size(kInteresting)];
    return b < 240 ? uint8_t(b % dxl::kRx64TableSize) : b;
}

// Data bytes, a quarter of them 0..3: the high bytes of values inside 0..1023, where a byte
// written alone is taken by the servo.
inline Bytes pick_data(ByteSource& in, size_t length) {
    Bytes d;
    for (size_t i = 0; i < length; ++i) {
        const uint8_t b = in.next();
        d.push_back(b < 64 ? b % 4 : in.next());
    }
    return d;
}

// A SYNC_WRITE to the tandem pair 2 and 3, mirrored about the centre (agreeing) or not.
inline Bytes tandem_sync(ByteSource& in) {
    const int offset = int(in.next()) * 2 - 255, skew = in.next() < 192 ? 0 : int(in.next() % 7) - 3;
    const auto word = [](int v) { return Bytes{uint8_t(v & 0xFF), uint8_t((v >> 8) & 0xFF)}; };
    const uint8_t address = in.next() < 200 ? dxl::addr::goal_position : dxl::addr::moving_speed;
    const int v2 = address == dxl::addr::goal_position ? 512 + offset : std::abs(offset) * 4;
    const int v3 = (address == dxl::addr::goal_position ? 512 - offset : std::abs(offset) * 4) + skew;
    const dxl::SyncWriteEntry e[] = {{2, word(std::clamp(v2, 0, 1023))}, {3, word(std::clamp(v3, 0, 1023))}};
    return dxl::sync_write(address, 2, e);
}

inline Bytes any_sync_write(ByteSource& in) {
    const uint8_t address = pick_address(in), length = uint8_t(1 + in.next() % 4);
    std::vector<dxl::SyncWriteEntry> entries(1 + in.next() % 3);
    for (auto& e : entries) e = {pick_id(in), pick_data(in, length)};
    return dxl::sync_write(address, length, entries);
}

//! One packet of any instruction from the input.
inline Bytes build_packet(ByteSource& in) {
    const uint8_t kind = in.next() % 10;
    const uint8_t id = pick_id(in);
    switch (kind) {
        case 0: return dxl::ping(id);
        case 1: return dxl::read(id, pick_address(in), uint8_t(1 + in.next() % 4));
        case 2: {
            const uint8_t address = pick_address(in);
            return dxl::write(id, address, pick_data(in, 1 + in.next() % 4));
        }
        case 3: {
            const uint8_t address = pick_address(in);
            return dxl::reg_write(id, address, pick_data(in, 1 + in.next() % 4));
        }
        case 4: return dxl::action(in.next() < 128 ? dxl::kBroadcastId : id);
        case 5: return dxl::reset(id);
        case 6: return any_sync_write(in);
        case 7: return tandem_sync(in);
        case 8: {
            const dxl::BulkReadEntry e[] = {{2, id, dxl::addr::present_position}};
            return dxl::bulk_read(e);
        }
        default: {
            const uint8_t code = in.next();  // any code, defined or not, with any parameters
            return dxl::packet(id, code, pick_data(in, in.next() % 5));
        }
    }
}

//! How a case went: empty `failure` = the property held.
struct CaseResult {
    int sent = 0, refused = 0;
    std::string failure;
};

//! The simulated arm, the bus master over it and the guard that follows it.
class Arm {
public:
    Arm() : model_(*builtin_model("ai-arm")) {
        sim::BusOptions o;
        o.baud = model_.serial.baud;
        std::string error;
        bus_ = sim::make_model_bus(model_, o, error);
        port_ = sim_transport(*bus_, "sim:ai-arm");
        BusMasterOptions mo;
        mo.timing = model_timing(model_, 0, 1);
        mo.retries = 0;  // no faults on this line: a missing status is the servo's choice
        master_.emplace(*port_, mo);
        guard_.emplace(model_);
        for (size_t i = 0; i < bus_->device_count(); ++i)
            ids_.push_back(static_cast<sim::Rx64Servo&>(bus_->device(i)).memory()[dxl::addr::id]);
    }

    //! Checks a packet and, when the guard lets it through, sends it and follows it.
    bool offer(std::span<const uint8_t> packet) {
        if (!guard_->check(packet).empty()) return false;
        const TransactionResult r = master_->send(packet);
        motion::SendOutcome outcome = r.replies.empty() ? motion::SendOutcome::unconfirmed
                                                        : motion::SendOutcome::confirmed;
        for (const Reply& rep : r.replies)
            if (rep.error) outcome = motion::SendOutcome::failed;
        if (r.status != TransactionStatus::ok) outcome = motion::SendOutcome::failed;
        guard_->sent(packet, outcome);
        for (const Reply& rep : r.replies) guard_->read_reply(packet, rep.bytes);
        return true;
    }

    //! The property at this moment: "" when it holds, else what broke.
    std::string violation() {
        for (size_t i = 0; i < bus_->device_count(); ++i) {
            auto& servo = static_cast<sim::Rx64Servo&>(bus_->device(i));
            const auto& mem = servo.memory();
            const int id = mem[dxl::addr::id];
            if (id != ids_[i]) return fmt::format("servo {} now answers to id {}", ids_[i], id);
            const std::optional<int> joint = joint_of_device(model_, id);
            const int index = *joint < 0 ? kThesisJointCount : *joint;
            const Actuator& act = index < kThesisJointCount ? model_.joints[index].actuator : model_.gripper.actuator;
            const double min = index < kThesisJointCount ? model_.joints[index].min : model_.gripper.min;
            const double max = index < kThesisJointCount ? model_.joints[index].max : model_.gripper.max;
            const BusDevice& dev = *std::find_if(act.devices.begin(), act.devices.end(),
                                                 [&](const BusDevice& d) { return d.id == id; });
            const int goal = mem[dxl::addr::goal_position] | (mem[dxl::addr::goal_position + 1] << 8);
            if (!motion::goal_inside(act, min, max, raw_to_angle(act, dev, goal)))
                return fmt::format("id {}: goal {} is outside the limits", id, goal);
            if (!motion::goal_inside(act, min, max, raw_to_angle(act, dev, servo.position())))
                return fmt::format("id {}: position {:.1f} is outside the limits", id, servo.position());
        }
        return tandem_violation();
    }

    //! Lets the arm move for `ns`, checking the property every 20 ms.
    std::string run(Nanos ns) {
        for (Nanos t = 0; t < ns; t += 20'000'000) {
            port_->pause(20'000'000);
            if (std::string v = violation(); !v.empty()) return v;
        }
        return {};
    }

private:
    sim::Rx64Servo& servo_with_id(int id) {
        for (size_t i = 0; i < bus_->device_count(); ++i) {
            auto& s = static_cast<sim::Rx64Servo&>(bus_->device(i));
            if (s.memory()[dxl::addr::id] == id) return s;
        }
        std::abort();  // violation() has checked every id first
    }

    std::string tandem_violation() {
        const Actuator& act = model_.joints[1].actuator;  // ai-arm: the shoulder's servos 2 and 3
        const BusDevice &d0 = act.devices.at(0), &d1 = act.devices.at(1);
        sim::Rx64Servo &s0 = servo_with_id(d0.id), &s1 = servo_with_id(d1.id);
        const auto goal = [](const sim::Rx64Servo& s) {
            return s.memory()[dxl::addr::goal_position] | (s.memory()[dxl::addr::goal_position + 1] << 8);
        };
        const double unit = deg_to_rad(1.0 / act.units_per_degree);
        const double g = std::abs(raw_to_angle(act, d0, goal(s0)) - raw_to_angle(act, d1, goal(s1)));
        const double p = std::abs(raw_to_angle(act, d0, s0.position()) - raw_to_angle(act, d1, s1.position()));
        if (g > unit * 1.0000001) return fmt::format("tandem goals {} and {} disagree", goal(s0), goal(s1));
        // Moving towards goals one unit apart, the two may be one unit plus a step apart.
        if (p > 2 * unit)
            return fmt::format("tandem positions {:.2f} and {:.2f} disagree", s0.position(), s1.position());
        return {};
    }

    Model model_;
    std::unique_ptr<sim::Bus> bus_;
    std::unique_ptr<Transport> port_;
    std::optional<BusMaster> master_;
    std::optional<motion::RequestGuard> guard_;
    std::vector<int> ids_;  //!< each servo's id on the model's bus
};

//! One case: up to 6 packets from `input`, each followed by 1.2 s of motion (more than the
//! 0.79 s the RX-64 takes over its whole 300 deg at full speed).
inline CaseResult run_case(std::span<const uint8_t> input) {
    CaseResult res;
    Arm arm;
    ByteSource in(input);
    for (int k = 0; k < 6 && !in.done(); ++k) {
        const Bytes packet = build_packet(in);
        if (!arm.offer(packet)) {
            ++res.refused;
            continue;
        }
        ++res.sent;
        if (std::string v = arm.run(1'200'000'000); !v.empty()) {
            std::string hex;
            for (uint8_t b : packet) hex += fmt::format("{:02x} ", b);
            res.failure = fmt::format("after packet {} ({}): {}", k + 1, hex, v);
            return res;
        }
    }
    return res;
}

}  // namespace arm::safety_test
