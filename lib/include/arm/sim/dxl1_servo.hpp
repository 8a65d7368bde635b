// A simulated Protocol 1.0 Dynamixel of any registry model (AX-12A, AX-18A, RX-24F, RX-28,
// RX-64, MX-28, MX-64, MX-106 with the 1.0 firmware): its control table as the registry holds it
// (data/servos/NAME.toml), every Protocol 1.0 instruction, motion in time.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "arm/protocol/dxl.hpp"
#include "arm/registry/servo_model.hpp"
#include "arm/sim/device.hpp"
#include "arm/sim/hand.hpp"

namespace arm::sim {

//! A simulated Protocol 1.0 servo: the model's whole control table (defaults, access, ranges),
//! PING, READ, WRITE, REG_WRITE + ACTION, RESET and SYNC_WRITE, and BULK_READ on the models whose
//! registry file says they answer it (the MX series: each listed servo answers in the order of the
//! request, right after the status packet of the servo listed before it; other models and unknown
//! codes get the instruction error), status return level, return delay time, the angle-limit,
//! range, checksum and instruction error bits, and motion toward the goal at the moving speed (0:
//! the model's no-load speed, which no speed exceeds) with Moving, Present Position and Present
//! Speed kept current. Modes by the angle limits: wheel mode (both 0) turns endlessly, bit 10 of
//! the moving speed turning CW; multi-turn mode (both at the model's multi_turn.angle_limits, MX
//! only) takes goals over several turns, Present Position = real position / resolution_divider +
//! multi_turn_offset; joint mode otherwise, whose goals outside the angle limits' range (0 ~ 4,095
//! on an MX) get the range error. Lock written 1 keeps the EEPROM area (and RESET) refused with
//! the range error until the servo is made anew (a power cycle). It hears and answers only at the
//! rate of its Baud Rate register (line_rate; the bus drops bytes at other rates), and answers
//! every request it hears, in order. The e-manual pages are the models' (data/servos/NAME.toml
//! names each).
class Dxl1Servo : public Device {
public:
    //! Servo `model` (Protocol 1.0, with a no-load speed: servo_simulated) with `id`, resting at
    //! raw position `position`, torque off, its baud-rate register set for `baud` [bit/s] when the
    //! model has that rate (as on an assembled arm), return delay honoured or not.
    Dxl1Servo(const registry::ServoModel& model, std::uint8_t id, int position, int baud,
              bool honor_return_delay);

    std::string label() const override;
    std::vector<int> ids() const override { return {memory_[a_.id]}; }
    void advance_to(Nanos t) override;
    void on_byte(std::uint8_t byte, Nanos t) override;
    std::vector<std::uint8_t> take_tx(Nanos t) override;
    Nanos next_event() const override { return replies_.empty() ? kNever : replies_.front().at; }
    //! The rate of its Baud Rate register [bit/s] (the model's list, else baud_clock / (value + 1)).
    int line_rate() const override;

    const registry::ServoModel& model() const { return *model_; }
    //! The control table as the servo holds it now (addresses 0 .. table_size - 1).
    const std::vector<std::uint8_t>& memory() const { return memory_; }
    //! Exact (sub-unit) present position [raw units].
    double position() const { return position_; }
    //! The exact position as Present Position counts it in the mode now (in multi-turn mode
    //! through the offset and the resolution divider) [raw units, sub-unit].
    double present_exact() const;
    //! Executes one complete instruction packet (already framed) at time t; returns the status
    //! packet to send, empty when none is due. Public for unit tests.
    std::vector<std::uint8_t> execute(std::span<const std::uint8_t> packet, Nanos t);

    //! Full speed, moving speed 0 [raw position units per s]: the no-load speed.
    double max_speed_units_per_s() const;
    //! A hand that moves the shaft along `path` while the torque is off (hand.hpp).
    void set_hand(HandPath path) { hand_ = std::move(path); }

private:
    //! Addresses of the registers the servo's own behaviour acts on (every 1.0 model has them).
    struct Addresses {
        std::uint16_t id, baud_rate, return_delay_time, cw_angle_limit, ccw_angle_limit, max_torque,
            status_return_level, torque_enable, goal_position, moving_speed, torque_limit,
            present_position, present_speed, present_voltage, present_temperature,
            registered_instruction, moving, lock, firmware_version, ram_start;
        std::optional<std::uint16_t> multi_turn_offset, resolution_divider;  //!< MX only
    };
    static Addresses addresses_of(const registry::ServoModel& model);

    int reg(std::uint16_t address) const;  //!< value of the register starting at address
    void set_reg(std::uint16_t address, int value);
    int reg_in(const std::vector<std::uint8_t>& image, std::uint16_t address) const;
    bool wheel_mode(const std::vector<std::uint8_t>& image) const;
    bool multi_turn_mode(const std::vector<std::uint8_t>& image) const;
    //! The goal register's value as a real position [raw units]: in multi-turn mode through the
    //! offset and divider (goal = real / divider + offset), else as it is.
    double goal_real() const;
    //! The real position a Present Position (or goal) value stands for, in the mode now: the
    //! inverse of present_of, so that a goal or the hand's point reads back as given.
    double real_of(double present) const;
    //! A real position as Present Position counts it in the mode now, unrounded [raw units].
    double present_real(double real) const;
    int present_of(double real) const;  //!< Present Position for a real position, in the mode now
    double units_per_deg() const;       //!< raw position units per degree of the shaft, in the mode now
    std::uint8_t check_goal_in_mode(const std::vector<std::uint8_t>& next) const;
    //! BULK_READ: this servo's status (now, when it is listed first, else once the servo listed
    //! before it has answered), nothing when it is not listed.
    std::vector<std::uint8_t> bulk_read(const dxl::BulkReadView& v, Nanos t);
    void hear_other_status(const dxl::PacketView& p, Nanos t);
    bool refused_by_table(std::uint16_t address, std::span<const std::uint8_t> data) const;
    std::uint8_t apply_write(std::uint16_t address, std::span<const std::uint8_t> data);
    std::uint8_t register_write(std::uint16_t address, std::span<const std::uint8_t> data);  //!< REG_WRITE
    std::uint8_t action();  //!< ACTION: the registered write, or the instruction error
    std::uint8_t check_mode_and_lock(std::uint16_t address, std::span<const std::uint8_t> data) const;
    std::uint8_t read_into(std::span<const std::uint8_t> params, std::vector<std::uint8_t>& out);
    void update_motion_registers();
    double speed_units_per_s() const;  //!< the moving speed in raw position units per s
    void power_on_state();             //!< what the servo measures at rest, the goal where it is
    void factory_reset();
    Nanos return_delay() const;

    const registry::ServoModel* model_;
    Addresses a_;
    int position_max_;          //!< the far end of joint mode: ccw_angle_limit's largest value [raw units]
    double units_per_deg_;      //!< position_max_ over the span it covers [raw units per degree]
    double turn_units_;         //!< a whole turn of the shaft in wheel mode [raw units]
    std::vector<std::uint8_t> memory_;
    double position_ = 0;  //!< [raw units]
    Nanos time_ = 0;
    bool honor_return_delay_;
    std::vector<std::uint8_t> rx_;  //!< bytes of the packet being received
    struct Reply {
        std::vector<std::uint8_t> bytes;
        Nanos at;  //!< when it may go on the line
    };
    std::deque<Reply> replies_;  //!< one per request answered, in the order of the requests
    bool locked_ = false;        //!< lock was written 1: EEPROM read-only until power-off
    Nanos last_byte_ = 0;
    bool has_registered_ = false;
    std::uint16_t registered_address_ = 0;
    std::vector<std::uint8_t> registered_data_;
    //! A BULK_READ status waiting for the status of the servo listed before it.
    struct PendingBulk {
        std::vector<std::uint8_t> bytes;
        std::uint8_t after_id = 0;      //!< the servo listed before this one
        std::size_t after_params = 0;   //!< the parameter count of its status (what it reads)
        Nanos until = 0;                //!< given up after this: that status did not come
    };
    std::optional<PendingBulk> pending_bulk_;
    HandPath hand_;
};

//! The factory memory of a 1.0 model: every register at its default (0 where the page gives none),
//! `id` and `firmware` in theirs.
std::vector<std::uint8_t> dxl1_default_memory(const registry::ServoModel& model, std::uint8_t id,
                                              std::uint8_t firmware);

}  // namespace arm::sim
