// The USB adapter's latency timer, read from a sysfs tree of the test's own (the layout of
// Linux's /sys/bus/usb-serial/devices/ttyUSBn/latency_timer).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "arm/transport/latency_timer.hpp"

namespace arm {
namespace {

namespace fs = std::filesystem;

struct FakeSysfs {
    fs::path root = fs::temp_directory_path() / ("armkit-sysfs-" + std::to_string(::getpid()));
    fs::path port = root / "dev" / "ttyUSB7";
    explicit FakeSysfs(const char* timer) {
        fs::create_directories(root / "dev");
        std::ofstream(port) << "";
        const fs::path dir = root / "sys/bus/usb-serial/devices/ttyUSB7";
        fs::create_directories(dir);
        if (timer) std::ofstream(dir / "latency_timer") << timer << "\n";
        fs::create_symlink(port, root / "dev" / "u2d2");  // a udev symlink to the adapter
    }
    ~FakeSysfs() { fs::remove_all(root); }
    std::string sysfs() const { return (root / "sys").string(); }
};

TEST(LatencyTimer, ReadsTheAdaptersTimerThroughASymlink) {
    FakeSysfs f("16");
    EXPECT_EQ(usb_latency_timer_ms((f.root / "dev/u2d2").string(), f.sysfs()), 16);
    const std::string w = latency_timer_warning((f.root / "dev/u2d2").string(), f.sysfs());
    EXPECT_NE(w.find("16 ms"), std::string::npos) << w;
    EXPECT_NE(w.find("devices/ttyUSB7/latency_timer"), std::string::npos) << w;
}

TEST(LatencyTimer, OneMillisecondNeedsNoWarning) {
    FakeSysfs f("1");
    EXPECT_EQ(usb_latency_timer_ms(f.port.string(), f.sysfs()), 1);
    EXPECT_EQ(latency_timer_warning(f.port.string(), f.sysfs()), "");
}

TEST(LatencyTimer, APortWithoutATimerHasNone) {
    FakeSysfs f(nullptr);
    EXPECT_EQ(usb_latency_timer_ms(f.port.string(), f.sysfs()), std::nullopt);
    EXPECT_EQ(usb_latency_timer_ms("/no/such/port", f.sysfs()), std::nullopt);
    EXPECT_EQ(latency_timer_warning(f.port.string(), f.sysfs()), "");
}

}  // namespace
}  // namespace arm
