// The latency timer of a USB serial adapter (FTDI's, as the ROBOTIS U2D2 has): the adapter holds
// received bytes up to this long before sending them to the host, 16 ms by default, which adds
// to every reply. Linux shows it in sysfs as /sys/bus/usb-serial/devices/ttyUSBn/latency_timer.
#pragma once

#include <optional>
#include <string>

namespace arm {

//! Above this, a control loop waits on the adapter rather than on the servos [ms]: the value
//! ROBOTIS's e-manual asks to set (Dynamixel Wizard 2.0, USB Latency Setting).
inline constexpr int kLatencyTimerWarnMs = 1;

//! The latency timer [ms] of the adapter behind `port` (a /dev/ttyUSBn or a symlink to one),
//! read under `sysfs` (default /sys; tests give a directory of their own); nullopt when the port
//! is no USB serial adapter with a latency timer, or it cannot be read.
std::optional<int> usb_latency_timer_ms(const std::string& port, const std::string& sysfs = "/sys");

//! The warning for a timer above kLatencyTimerWarnMs, saying how to lower it; "" otherwise.
std::string latency_timer_warning(const std::string& port, const std::string& sysfs = "/sys");

}  // namespace arm
