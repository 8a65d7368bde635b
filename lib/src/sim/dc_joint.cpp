// DC joint controllers on the simulated bus: the firmware's portable C core (fw_joint.h) with its
// motor + encoder + counter model (fw_motor.h), stepped at the firmware's 1 kHz control tick.
// The core is compiled into the library when the firmware target armfw_core is built
// (CMakeLists links it into `arm`); without it a DC model cannot be simulated and says so.
#include "sim/dc_joint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "arm/base/checked_int.hpp"

// lib/CMakeLists.txt defines ARM_HAVE_FIRMWARE_CORE=1 when it links the firmware's portable core
// (firmware/CMakeLists.txt, armfw_core); without it the DC arm has no simulated controllers.
#if ARM_HAVE_FIRMWARE_CORE
extern "C" {
#include "fw_joint.h"
#include "fw_motor.h"
}
#endif

namespace arm::sim {

#if ARM_HAVE_FIRMWARE_CORE

namespace {

constexpr Nanos kTickNs = 1'000'000'000 / FW_TICK_HZ;

class DcController final : public Device {
public:
    DcController(const fw_config& config, const fw_motor_params& motor) {
        fw_motor_init(&motor_, &motor, 0.0, 0, 0);
        ok_ = fw_init(&joint_, &config, motor_.cw, motor_.ccw) != 0;
    }
    bool ok() const { return ok_; }
    std::string label() const override { return fmt::format("DC controller id {}", joint_.cfg.id); }
    std::vector<int> ids() const override { return {joint_.cfg.id}; }
    void advance_to(Nanos t) override {
        // The motor sees the outputs of the last tick until the next one (piecewise constant).
        while (next_tick_ <= t) {
            fw_motor_step(&motor_, static_cast<double>(next_tick_ - motor_time_) * 1e-9, fw_duty(&joint_),
                          fw_bridge(&joint_));
            motor_time_ = next_tick_;
            fw_control_tick(&joint_, motor_.cw, motor_.ccw);
            next_tick_ += kTickNs;
        }
        if (t > time_) time_ = t;
    }
    void on_byte(std::uint8_t byte, Nanos) override { fw_uart_rx_byte(&joint_, byte); }
    std::vector<std::uint8_t> take_tx(Nanos) override {
        std::vector<std::uint8_t> out;
        while (fw_uart_tx_pending(&joint_)) out.push_back(fw_uart_tx_pop(&joint_));
        return out;
    }
    Nanos next_event() const override { return fw_uart_tx_pending(&joint_) ? time_ : next_tick_; }

private:
    fw_joint joint_{};
    fw_motor motor_{};
    bool ok_ = false;
    Nanos time_ = 0, motor_time_ = 0, next_tick_ = kTickNs;
};

}  // namespace

bool dc_simulation_available() { return true; }

std::unique_ptr<Device> make_dc_controller(const Model&, const Actuator&, const BusDevice& device,
                                           const DriveTrain& drive, const BusOptions& options,
                                           std::string& error) {
    fw_config c{};
    // The firmware holds the drive train as 16-bit integers; the model file's ranges keep each
    // within one (lib/src/model/field_ranges.hpp), a built-in model needs no rounding.
    auto u16 = [](double v) { return checked_round<std::uint16_t>(v).value_or(0); };
    fw_config_default(&c, static_cast<std::uint8_t>(device.id), u16(drive.gear_ratio),
                      u16(drive.encoder_cpr), u16(drive.no_load_rpm));
    // docs/dc-protocol.md: the reply slot is 2 ms at 115200 baud and scales with the baud rate.
    if (options.baud > 0)
        c.slot_ticks = static_cast<std::uint8_t>(std::clamp(std::lround(2.0 * 115200.0 / options.baud), 1L, 255L));
    fw_motor_params p{};
    fw_motor_params_init(&p, drive.no_load_rpm, drive.stall_torque_mnm, drive.gear_ratio, drive.encoder_cpr);
    auto dev = std::make_unique<DcController>(c, p);
    if (!dev->ok()) {
        error = fmt::format("controller id {}: the firmware rejected its configuration (gear {}, cpr {})",
                            device.id, drive.gear_ratio, drive.encoder_cpr);
        return nullptr;
    }
    return dev;
}

#else

bool dc_simulation_available() { return false; }

std::unique_ptr<Device> make_dc_controller(const Model&, const Actuator&, const BusDevice& device,
                                           const DriveTrain&, const BusOptions&, std::string& error) {
    error = fmt::format("controller id {}: the firmware core (armfw_core) is not built in", device.id);
    return nullptr;
}

#endif

}  // namespace arm::sim
