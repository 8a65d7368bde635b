// A simulated Protocol 2.0 Dynamixel (X series, MX with the 2.0 firmware) of any registry model:
// its control table from data/servos/NAME.toml, every Protocol 2.0 instruction, the operating
// modes and the velocity profile, the multi-servo replies in turn. Facts from the ROBOTIS
// e-manual (docs/en/dxl/protocol2.md and the model's page); the model of what the page leaves
// open is docs/simulator.md's.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "arm/registry/servo_model.hpp"
#include "arm/sim/device.hpp"
#include "arm/sim/hand.hpp"

namespace arm::sim {

namespace dxl2sim {
class ControlTable;
struct Shaft;
}  // namespace dxl2sim

//! One Protocol 2.0 servo on the simulated bus.
//!
//! - READ, WRITE, REG_WRITE + ACTION, SYNC/BULK WRITE are held to the control table: the access
//!   error for read-only and undefined addresses and for the EEPROM area while Torque Enable is
//!   1; the data length error for part of a register; the data range error outside a register's
//!   range; the data limit error outside the limit register bounding it (goal_velocity by
//!   velocity_limit; goal_position by the position limits in position mode). Indirect data reads
//!   and writes its target.
//! - PING answers at any status return level; broadcast PING is answered by every servo, in ID
//!   order, each in its own slot after its return delay. SYNC_READ and BULK_READ are answered in
//!   the order of the request, each servo after the one before it; FAST_SYNC_READ and
//!   FAST_BULK_READ by one combined reply that the servos build in turn, each appending its slot
//!   and the running CRC.
//! - Status return level 0 answers PING only, 1 also the reads, 2 everything; a broadcast
//!   READ or WRITE is never answered. Return Delay Time (2 us units) before each reply.
//! - FACTORY_RESET (all; all but ID; all but ID and baud rate; the broadcast reset of all is
//!   ignored), REBOOT (RAM to its initial values, torque off, hardware error cleared), CLEAR
//!   (multi-turn position into one turn, refused while moving), CONTROL_TABLE_BACKUP on models
//!   that have backup_ready.
//! - The shaft moves in the operating mode's way (dxl2_motion.hpp); Hardware Error Status sets
//!   the alert bit of every status, and the errors its Shutdown mask names switch the torque off
//!   until REBOOT.
//! - It hears and answers only at the rate of its Baud Rate register (a changed rate takes
//!   effect once the status of the write that changed it has been sent).
class Dxl2Servo final : public Device {
public:
    //! Servo `id` of `model` (a Protocol 2.0 model of the registry), its Baud Rate register set for
    //! `baud` [bit/s] when the model lists that rate (else its initial value), resting at raw
    //! position `position`, torque off. `honor_return_delay`: replies wait their return delay
    //! (a timed bus) or go at once.
    Dxl2Servo(const registry::ServoModel& model, uint8_t id, int baud, int position, bool honor_return_delay);
    ~Dxl2Servo() override;

    std::string label() const override;
    std::vector<int> ids() const override;
    void advance_to(Nanos t) override;
    void on_byte(uint8_t byte, Nanos t) override;
    std::vector<uint8_t> take_tx(Nanos t) override;
    Nanos next_event() const override;
    int line_rate() const override { return line_rate_; }

    const registry::ServoModel& model() const { return *model_; }
    //! A register's value now, by name (tests, arm-bus-sim's summary); 0 for an unknown name.
    int64_t value(std::string_view register_name) const;
    //! Fault injection: sets bits of Hardware Error Status (the e-manual's Shutdown bits: 0x01
    //! input voltage, 0x04 overheating, 0x08 motor encoder, 0x10 electrical shock, 0x20
    //! overload); those the Shutdown register names switch the torque off.
    void raise_hardware_error(uint8_t bits);
    //! raise_hardware_error(bits) once the servo's clock reaches `at` [ns] (arm-bus-sim --fault):
    //! a client sees it from its first request after that time.
    void raise_hardware_error_at(uint8_t bits, Nanos at);
    //! Fault injection: what a sensor reads (present_temperature, present_input_voltage) in its
    //! register's raw units. Returns false for a register the model does not have.
    bool set_sensor(std::string_view register_name, int64_t raw);
    //! A hand that moves the shaft along `path` while the torque is off (hand.hpp).
    void set_hand(HandPath path) { hand_ = std::move(path); }

private:
    //! Drops a packet cut short once the next one's header arrives after a pause (on_byte).
    void resync_on_header();
    //! A reply waiting for its moment: a time, or its turn among the servos answering one request.
    struct Turn {
        enum class Kind { at_time, after_status, after_bytes } kind = Kind::at_time;
        Nanos at = kNever;
        uint8_t previous_id = 0;   //!< after_status: the servo answering before this one
        size_t previous_bytes = 0; //!< after_bytes: bytes of the combined reply before this slot
        bool fast = false;         //!< a slot of a combined fast-read reply
        bool first = false;        //!< the first slot: it sends the header too
        uint16_t length = 0;       //!< LEN of the combined reply
        std::vector<uint8_t> bytes;  //!< a status packet, or a slot's error, id and data
        //! What the servo does once the reply is on the line (the status of a REBOOT or a
        //! FACTORY_RESET goes out before the servo restarts).
        enum class Then { nothing, reboot, reset_all, reset_keep_id, reset_keep_id_and_baud } then = Then::nothing;
    };

    void execute(std::span<const uint8_t> packet, Nanos t);
    void hear_status(uint8_t id, Nanos t);
    void hear_byte(Nanos t);
    void reply(uint8_t error, std::span<const uint8_t> data, Nanos t, Turn::Then then = Turn::Then::nothing);
    //! Does what a sent reply (or an unanswered request) leaves to do.
    void finish(Turn::Then then);
    void queue(Turn turn);
    Nanos return_delay() const;
    std::vector<uint8_t> fast_slot_bytes(const Turn& turn) const;
    uint8_t status_error(uint8_t error) const;
    void update_line_rate();

    // Instructions (dxl2_servo_instructions.cpp).
    void do_read(std::span<const uint8_t> params, Nanos t);
    uint8_t do_write(uint16_t address, std::span<const uint8_t> data);
    uint8_t do_reg_write(std::span<const uint8_t> params);
    uint8_t do_action();
    uint8_t do_clear(std::span<const uint8_t> params);
    uint8_t do_backup(std::span<const uint8_t> params);
    void do_factory_reset(std::span<const uint8_t> params, bool broadcast, bool answers, Nanos t);
    void do_multi_read(uint8_t instruction, std::span<const uint8_t> params, Nanos t);
    void do_multi_write(uint8_t instruction, std::span<const uint8_t> params);
    void react_to_write(uint16_t address, size_t size, int64_t old_homing_offset);

    const registry::ServoModel* model_;
    std::unique_ptr<dxl2sim::ControlTable> table_;
    std::unique_ptr<dxl2sim::Shaft> shaft_;
    bool honor_return_delay_;
    Nanos time_ = 0;
    Nanos last_byte_ = 0;
    //! Bytes heard since the last pause on the line (this one included): a header resyncs only
    //! when its first byte came after a pause.
    size_t since_pause_ = 0;
    int line_rate_ = 0;
    std::vector<uint8_t> rx_;     //!< bytes of the packet being received
    std::vector<uint8_t> heard_;  //!< bytes on the line since the last request (fast-read slots)
    std::deque<Turn> turns_;
    HandPath hand_;
    struct PendingFault {
        Nanos at = 0;
        uint8_t bits = 0;
    };
    std::vector<PendingFault> pending_faults_;  //!< raise_hardware_error_at's, in no order
    bool registered_ = false;
    uint16_t registered_address_ = 0;
    std::vector<uint8_t> registered_data_;
    std::vector<uint8_t> backup_;  //!< CONTROL_TABLE_BACKUP's stored table, empty until stored
};

}  // namespace arm::sim
