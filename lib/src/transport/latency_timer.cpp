// The latency timer of a USB serial adapter (latency_timer.hpp).
#include "arm/transport/latency_timer.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

namespace arm {

std::optional<int> usb_latency_timer_ms(const std::string& port, const std::string& sysfs) {
    std::error_code ec;
    const std::filesystem::path device = std::filesystem::canonical(port, ec);
    if (ec) return std::nullopt;
    const std::string name = device.filename().string();
    std::ifstream in(std::filesystem::path(sysfs) / "bus/usb-serial/devices" / name / "latency_timer");
    int ms = -1;
    if (!(in >> ms) || ms < 0) return std::nullopt;
    return ms;
}

std::string latency_timer_warning(const std::string& port, const std::string& sysfs) {
    const std::optional<int> ms = usb_latency_timer_ms(port, sysfs);
    if (!ms || *ms <= kLatencyTimerWarnMs) return {};
    std::error_code ec;
    const std::string name = std::filesystem::canonical(port, ec).filename().string();
    return fmt::format("{}: the USB adapter's latency timer is {} ms: each reply can wait that long in the "
                       "adapter; lower it to 1 ms with 'echo 1 | sudo tee /sys/bus/usb-serial/devices/{}/latency_timer' "
                       "(until it is unplugged; a udev rule with ATTR{{latency_timer}}=\"1\" makes it stay)",
                       port, *ms, name);
}

}  // namespace arm
