// The control table of a simulated Protocol 2.0 servo, held to its registry model
// (data/servos/NAME.toml): what a READ or WRITE from the host may do to it, with the e-manual's
// error numbers (docs/en/dxl/protocol2.md, Status Packet: Error). Internal to part `sim`.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/servo_model.hpp"

namespace arm::sim::dxl2sim {

//! What FACTORY_RESET keeps (its option byte).
enum class ResetKeeps { nothing, id, id_and_baud };

class ControlTable {
public:
    explicit ControlTable(const registry::ServoModel& model);

    const registry::ServoModel& model() const { return *model_; }
    //! Every register at its initial value (writable ones without one at 0; what the servo
    //! measures stays); `keeps` names those that stay as they are.
    void reset_to_defaults(ResetKeeps keeps = ResetKeeps::nothing);
    //! Only the RAM area at its initial values (REBOOT: the EEPROM area is kept).
    void reset_ram();

    //! The value of register `name` (two's complement for a signed register); 0 for a name the
    //! model does not have, so that a model without a register behaves as if it read 0.
    int64_t get(std::string_view name) const;
    //! Sets register `name` without the host's checks (the servo's own state: present values).
    //! Does nothing for a name the model does not have.
    void set(std::string_view name, int64_t value);
    bool has(std::string_view name) const { return model_->find(name) != nullptr; }

    //! A READ of `length` bytes at `address`: the bytes (indirect data read through to their
    //! targets; gaps between registers read 0), or the access error past the table's end.
    std::optional<std::vector<uint8_t>> read(uint16_t address, uint16_t length) const;
    //! A WRITE: checks it whole (access, data length, range, limit; EEPROM refused while torque is
    //! on) and applies it only when every check passes. Returns the error number (0 = done).
    //! `position_limits`: the operating mode bounds goal_position by the position limits.
    uint8_t write(uint16_t address, std::span<const uint8_t> data, bool position_limits);
    //! The same checks without applying (REG_WRITE registers only what ACTION could apply).
    uint8_t check_write(uint16_t address, std::span<const uint8_t> data, bool position_limits) const;

    //! The registers a write touches, by name (after indirect addressing), for the servo's
    //! reactions (a new goal, a new operating mode).
    std::vector<std::string_view> touched(uint16_t address, size_t size) const;
    //! The whole table as raw bytes (CONTROL_TABLE_BACKUP stores the EEPROM area of it).
    const std::vector<uint8_t>& bytes() const { return memory_; }
    void restore_eeprom(const std::vector<uint8_t>& saved);

private:
    //! Where a byte written or read at `address` lands: its indirect target for indirect data.
    uint16_t target_of(uint16_t address) const;
    //! The target bytes of a write, in order: (target address, byte).
    std::vector<std::pair<uint16_t, uint8_t>> targets(uint16_t address, std::span<const uint8_t> data) const;
    uint8_t check_register(const registry::Register& reg, const std::vector<uint8_t>& image,
                           bool position_limits) const;
    int64_t value_in(const registry::Register& reg, const std::vector<uint8_t>& image) const;

    const registry::ServoModel* model_;
    std::vector<uint8_t> memory_;
    //! For each address: the address of the indirect_address register that redirects it, or 0
    //! (no register of the table at address 0 is an indirect address).
    std::vector<uint16_t> indirect_of_;
};

}  // namespace arm::sim::dxl2sim
