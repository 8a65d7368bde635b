// Setting up one Dynamixel servo (what arm-servo does): who it is (PING, and for Protocol 1.0 a
// READ of its model number, looked up in the registry), its registers by name, read and written
// with the registry's access, range and EEPROM lock checked before anything is sent, a new ID
// (refused when a servo already answers at it), a new baud rate (a rate the model has, and
// success only once a PING at the new rate answers), REBOOT and FACTORY_RESET.
//
// Facts: ROBOTIS e-manual, docs/en/dxl/protocol2.md and docs/en/dxl/protocol1.md (the
// instructions; 1.0 has no REBOOT and one RESET of everything), and each model's page
// (data/servos/*.toml): torque_enable locks the EEPROM area of the X series and MX 2.0 ("the
// EEPROM area can not be written while Torque Enable is 1"), lock that of the 1.0 series until
// the power is cut.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arm/registry/servo_model.hpp"
#include "arm/transport/bus_master.hpp"
#include "arm/transport/port.hpp"

namespace arm::setup {

enum class Status {
    ok,
    refused,       //!< not sent: it would be unsafe or cannot work (the message says why and what to do)
    no_reply,      //!< the servo did not answer (after the retries)
    io_error,      //!< the port failed
    device_error,  //!< the servo answered with an error
};

struct Outcome {
    Status status = Status::ok;
    std::string message;  //!< what happened, for every status but ok (and notes for ok)
    bool ok() const { return status == Status::ok; }
};

//! The servo being set up.
struct Servo {
    int id = 1;
    int protocol = 2;  //!< 1 or 2
    int baud = 0;      //!< the line rate it answers at [bit/s]
    int model_number = 0;
    int firmware = -1;  //!< -1: not read
    const registry::ServoModel* model = nullptr;  //!< nullptr: a model number the registry does not know
};

struct LinkOptions {
    int retries = 2;
    double latency_ms = 20;  //!< the adapter's and the system's latency, added to every timeout [ms]
    bool echo = false;       //!< the adapter echoes what it sends
};

//! A bus master's options for servos of `protocol` (1 or 2) at `baud` [bit/s]: the link's retries,
//! latency and echo, the longest return delay any registry model can be set to (the servo's own
//! is not known before it is read), and `model` for servos the master has not been told of.
BusMasterOptions master_options(int protocol, int baud, const LinkOptions& o, const registry::ServoModel* model);

//! Opens the port at a rate [bit/s] (a fresh open: a transport has one rate).
using OpenAt = std::function<OpenResult(int baud)>;

//! Who answers at `id` on `transport` (at `baud`): `protocol` 1 or 2, or 0 to try 2.0 and then
//! 1.0. no_reply when nothing answers; refused when the model number is not in the registry.
Outcome identify(Transport& transport, int baud, int id, int protocol, const LinkOptions& options, Servo& out);

//! A register's value as text: "2048 (180.0 deg)", "1 " for a unit without a factor; six-byte
//! registers as hex bytes.
std::string value_text(const registry::ServoModel& model, const registry::Register& reg, int64_t value);

//! One servo's registers over a bus master of its protocol.
class Session {
public:
    Session(Transport& transport, Servo servo, const LinkOptions& options);

    const Servo& servo() const { return servo_; }
    BusMaster& master() { return master_; }

    //! A register's value (decode_value of the bytes read).
    Outcome read(const registry::Register& reg, int64_t& value);
    //! The whole control table, address 0 to table_size() - 1, in one READ.
    Outcome read_table(std::vector<std::uint8_t>& bytes);
    //! Writes `value` (checked against the register's access and range, and for the EEPROM area
    //! its lock: with torque on, refused unless `torque_off`, which switches it off first), then
    //! reads it back where the status return level lets the servo answer. status_return_level
    //! itself: the level in force is read first (none answered: 0), so that the WRITE waits only
    //! for the status that level sends; a new level 0, where no READ is answered, is confirmed by
    //! what still works: a PING answered and a READ not (the message says so).
    Outcome write(const registry::Register& reg, int64_t value, bool torque_off);
    //! Writes a new ID, refused when a servo answers a PING at it; confirmed by a PING there.
    Outcome set_id(int new_id, bool torque_off);
    //! Writes the baud_rate value of `bps` (refused for a rate the model does not list); the
    //! servo answers at the new rate from then on: confirm_baud says whether it does.
    Outcome write_baud(int bps, bool torque_off);
    //! REBOOT (Protocol 2.0 only).
    Outcome reboot();
    //! FACTORY_RESET; Protocol 1.0 has only the reset of everything.
    Outcome factory_reset(std::uint8_t option);

private:
    Outcome transact(const std::vector<std::uint8_t>& packet, const std::string& what, TransactionResult& result);
    Outcome check_eeprom(const registry::Register& reg, bool torque_off);
    Outcome send_write(const registry::Register& reg, const std::vector<std::uint8_t>& bytes);
    Outcome write_level(const registry::Register& reg, int64_t value, const std::vector<std::uint8_t>& bytes);
    Outcome confirm_level_zero(const registry::Register& reg);
    Transport& transport_;
    Servo servo_;
    BusMaster master_;
};

//! After write_baud: closes `port`, opens it at `bps` and PINGs the servo there. ok only when it
//! answers; else the message says where the servo may be and how to get it back.
Outcome confirm_baud(std::unique_ptr<Transport>& port, const OpenAt& open, const Servo& servo, int bps,
                     const LinkOptions& options);

//! Where a factory reset with `option` (dxl2::FactoryResetOption; Protocol 1.0 resets everything)
//! leaves `servo`: the model's initial id unless the option keeps the id, the rate of its initial
//! baud_rate unless it keeps the rate (the standard rate that value serves, 57,600 bit/s for
//! value 34 on a 1.0 model), else as it was.
Servo servo_after_reset(const Servo& servo, std::uint8_t option);

//! After factory_reset: PINGs the servo where servo_after_reset says it is now, reopening the
//! port at that rate when it differs from the line's. ok only when it answers there; else the
//! message says where it may be and how to find it.
Outcome confirm_reset(std::unique_ptr<Transport>& port, const OpenAt& open, const Servo& after, int line_baud,
                      const LinkOptions& options);

//! The rates the model's baud_rate register lists, "9600, 57600, ..." [bit/s].
std::string baud_list(const registry::ServoModel& model);

}  // namespace arm::setup
