// A simulated RX-64 servo (ROBOTIS e-manual, RX-64): its control table, every Protocol 1.0
// instruction, motion in time.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "arm/protocol/control_table.hpp"
#include "arm/sim/device.hpp"

namespace arm::sim {

// ---- RX-64 ------------------------------------------------------------------------------

//! A simulated ROBOTIS RX-64: the full control table (EEPROM and RAM, as data/servos/RX-64.toml
//! holds it: defaults, access, ranges), every
//! Protocol 1.0 instruction (PING, READ, WRITE, REG_WRITE + ACTION, RESET, SYNC_WRITE; BULK_READ
//! and unknown codes give the instruction error), status return level, return delay time, the
//! angle-limit, range, checksum and instruction error bits, and motion toward the goal at the
//! moving speed with Moving, Present Position and Present Speed kept current (wheel mode: bit 10
//! of the moving speed turns CW). Lock written 1 keeps the EEPROM area (and RESET) refused with
//! the range error until the servo is made anew (a power cycle). It hears and answers only at
//! the rate of its Baud Rate register (line_rate; the bus drops bytes at other rates), and
//! answers every request it hears, in order.
class Rx64Servo final : public Device {
public:
    //! Servo with `id` resting at raw position `position` (0..1023), torque off, its baud-rate
    //! register set for `baud` [bit/s] (as on an assembled arm), return delay honoured or not.
    Rx64Servo(std::uint8_t id, int position, int baud, bool honor_return_delay);

    std::string label() const override;
    std::vector<int> ids() const override { return {memory_[dxl::addr::id]}; }
    void advance_to(Nanos t) override;
    void on_byte(std::uint8_t byte, Nanos t) override;
    std::vector<std::uint8_t> take_tx(Nanos t) override;
    Nanos next_event() const override { return replies_.empty() ? kNever : replies_.front().at; }
    //! The rate of its Baud Rate register [bit/s]: 2,000,000 / (value + 1).
    int line_rate() const override;

    //! The control table as the servo holds it now (addresses 0..49).
    const std::array<std::uint8_t, dxl::kRx64TableSize>& memory() const { return memory_; }
    //! Exact (sub-unit) present position [raw units].
    double position() const { return position_; }
    //! Executes one complete instruction packet (already framed) at time t; returns the status
    //! packet to send, empty when none is due. Public for unit tests.
    std::vector<std::uint8_t> execute(std::span<const std::uint8_t> packet, Nanos t);

    //! Full speed with moving speed 0 [raw position units per s] (RX-64 at 18 V: 0.157 s/60°).
    static double max_speed_units_per_s();

private:
    int reg(std::uint8_t address) const;  //!< value of the register starting at address
    void set_reg(std::uint8_t address, int value);
    std::uint8_t apply_write(std::uint8_t address, std::span<const std::uint8_t> data);
    std::uint8_t register_write(std::uint8_t address, std::span<const std::uint8_t> data);  //!< REG_WRITE
    std::uint8_t action();  //!< ACTION: the registered write, or the instruction error
    std::uint8_t check_mode_and_lock(std::uint8_t address, std::span<const std::uint8_t> data) const;
    void update_motion_registers();
    double speed_units_per_s() const;  //!< the moving speed in raw position units per s
    void factory_reset();

    std::array<std::uint8_t, dxl::kRx64TableSize> memory_{};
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
    std::uint8_t registered_address_ = 0;
    std::vector<std::uint8_t> registered_data_;
};

}  // namespace arm::sim
