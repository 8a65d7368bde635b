// Reading where Protocol 2.0 servos are (present_position.hpp) on the simulated XM430-W350s:
// values worked by hand from the e-manual (docs/en/dxl/x/xm430-w350.md: Present Position(132),
// 0.088 deg a tick; Moving(122); Status Return Level(68)).
#include <gtest/gtest.h>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"
#include "arm/transport/present_position.hpp"

namespace arm {
namespace {

constexpr std::uint16_t kTorque = 64, kLevel = 68, kGoal = 116;

const registry::ServoModel& xm430() { return *registry::find_servo("XM430-W350"); }

struct Servos {
    Servos() {
        sim::BusOptions bo;
        bo.baud = 1'000'000;
        bus = sim::make_servo_bus({sim::ServoGroup{&xm430(), {1, 2}, 0}}, bo);
        port = sim_transport(*bus, "sim");
        BusMasterOptions o;
        o.protocol = Protocol::dynamixel2;
        o.timing.baud = 1'000'000;
        o.timing.return_delay_us = 500;  // Return Delay Time 250 x 2 us, the initial value
        o.servo_model = &xm430();
        master.emplace(*port, o);
    }
    void write(int id, std::uint16_t address, std::uint32_t value, int size) {
        ASSERT_EQ(master->send(dxl2::write(static_cast<std::uint8_t>(id), address, dxl2::value_bytes(value, size))).status,
                  TransactionStatus::ok);
    }
    std::unique_ptr<sim::Bus> bus;
    std::unique_ptr<Transport> port;
    std::optional<BusMaster> master;
};

TEST(PresentPosition, ReadsRawAndDegrees) {
    Servos s;
    // At rest in the middle of the span: 2048 ticks x 0.088 deg = 180.224 deg.
    const PositionReading p = read_present_position(*s.master, 1, xm430());
    ASSERT_TRUE(p.ok()) << p.failure << p.transaction.message;
    EXPECT_EQ(p.raw, 2048);
    EXPECT_NEAR(p.deg, 180.224, 1e-9);
}

TEST(PresentPosition, WaitsUntilStillThenReadsTheGoal) {
    Servos s;
    s.write(2, kTorque, 1, 1);
    s.write(2, kGoal, 1024, 4);
    const std::pair<int, const registry::ServoModel*> both[] = {{1, &xm430()}, {2, &xm430()}};
    // Not yet there: read at once, id 2 is between 2048 and 1024.
    const PositionReading moving = read_present_position(*s.master, 2, xm430());
    ASSERT_TRUE(moving.ok());
    EXPECT_GT(moving.raw, 1024);
    // A wait too short for the move (1 ms) names the servo still moving.
    EXPECT_EQ(wait_until_still(*s.master, both, 1'000'000, 1'000'000).moving_id, 2);
    const StillResult still = wait_until_still(*s.master, both, 30'000'000'000, 20'000'000);
    ASSERT_TRUE(still.ok()) << still.read.failure;
    const PositionReading p = read_present_position(*s.master, 2, xm430());
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(p.raw, 1024);
    EXPECT_NEAR(p.deg, 90.112, 1e-9);  // 1024 x 0.088
}

TEST(PresentPosition, NoReadingWithoutAStatus) {
    Servos s;
    s.write(1, kLevel, 0, 1);  // PING only: a READ goes unanswered
    const PositionReading p = read_present_position(*s.master, 1, xm430());
    EXPECT_FALSE(p.ok());
    EXPECT_EQ(p.raw, 0);
    EXPECT_NE(p.failure.find("no reading from id 1: it answers no READ (status return level 0)"), std::string::npos)
        << p.failure;
    EXPECT_FALSE(p.device_error);
    // A servo that is not there: the transaction's failure, no reading either.
    const PositionReading gone = read_present_position(*s.master, 3, xm430());
    EXPECT_EQ(gone.transaction.status, TransactionStatus::no_reply);
    EXPECT_FALSE(gone.ok());
}

}  // namespace
}  // namespace arm
