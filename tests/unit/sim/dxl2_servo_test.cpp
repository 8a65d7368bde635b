// The simulated Protocol 2.0 servo against the ROBOTIS e-manual: the worked packets of
// docs/en/dxl/protocol2.md (bytes copied from the page, CRCs included), the control-table
// includes of the X series, and hand-worked motion.
#include <gtest/gtest.h>

#include <cmath>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/bus.hpp"
#include "arm/sim/dxl2_servo.hpp"

namespace arm::sim {
namespace {

using Bytes = std::vector<uint8_t>;
constexpr uint8_t kAccessError = 0x07, kDataLength = 0x05, kDataRange = 0x04, kDataLimit = 0x06;
constexpr uint8_t kAlert = 0x80;

const registry::ServoModel& xm430() { return *registry::find_servo("XM430-W350"); }

std::unique_ptr<Dxl2Servo> servo(uint8_t id, int position = 0, const char* model = "XM430-W350") {
    return std::make_unique<Dxl2Servo>(*registry::find_servo(model), id, 1'000'000, position, false);
}

// Feeds a request to one servo and returns its reply (untimed: at once).
Bytes ask(Dxl2Servo& s, const Bytes& request, Nanos t = 0) {
    s.advance_to(t);
    for (auto b : request) s.on_byte(b, t);
    s.advance_to(t);
    return s.take_tx(t);
}

// The error byte of a single status reply, or -1 when there is none.
int error_of(const Bytes& reply) {
    const auto r = dxl2::parse_packet(reply);
    if (r.status != dxl2::ParseStatus::ok || !r.frame.is_status() || r.frame.params.empty()) return -1;
    return r.frame.params[0];
}

Bytes write(uint8_t id, const char* name, int64_t value) {
    const registry::Register& r = *xm430().find(name);
    return dxl2::write(id, r.address, dxl2::value_bytes(static_cast<uint32_t>(value), r.size));
}

Bus bus(bool timed) {
    BusOptions o;
    o.baud = 1'000'000;
    o.timed = timed;
    return Bus(o);
}

Bytes round_trip(Bus& b, const Bytes& request, Nanos wait = 50'000'000) {
    const Nanos t = b.now();
    b.host_send(request, t);
    b.run_until(t + wait);
    Bytes got;
    b.take_host_rx(b.now(), got);
    return got;
}

// ---- the e-manual's worked examples (protocol2.md) -------------------------------------------

TEST(Dxl2Servo, ReadOfPresentPositionIsTheManualsStatusPacket) {
    // "ID1(XM430-W210): Present Position(132, 0x0084, 4[byte]) = 166(0x000000A6)".
    auto s = servo(1, 166);
    const Bytes read = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15};
    const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0};
    EXPECT_EQ(ask(*s, read), status);
}

TEST(Dxl2Servo, WriteOfGoalPositionIsAnsweredWithTheManualsStatus) {
    auto s = servo(1);
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    // "Write 512(0x00000200) to Goal Position(116, 0x0074, 4[byte])".
    const Bytes w = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00, 0x00, 0xCA, 0x89};
    const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C};
    EXPECT_EQ(ask(*s, w), status);
    EXPECT_EQ(s->value("goal_position"), 512);
}

TEST(Dxl2Servo, SyncReadIsAnsweredInTheRequestsOrderWithTheManualsPackets) {
    for (const bool timed : {false, true}) {
        SCOPED_TRACE(timed ? "timed" : "untimed");
        Bus b = bus(timed);
        // Added in the other order: the request's order decides, not the bus's.
        b.add_device(std::make_unique<Dxl2Servo>(xm430(), 2, 1'000'000, 2079, timed));
        b.add_device(std::make_unique<Dxl2Servo>(xm430(), 1, 1'000'000, 166, timed));
        const Bytes sync_read = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84,
                                 0x00, 0x04, 0x00, 0x01, 0x02, 0xCE, 0xFA};
        const Bytes expected = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0,
                                0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x08, 0x00, 0x00, 0xBA, 0xBE};
        EXPECT_EQ(round_trip(b, sync_read), expected);
        EXPECT_EQ(b.stats().collisions, 0);
    }
}

TEST(Dxl2Servo, BulkReadIsAnsweredWithTheManualsPackets) {
    Bus b = bus(true);
    auto one = servo(1), two = servo(2);
    // "ID1: Present Voltage(144) = 119(0x0077); ID2: Present Temperature(146) = 36(0x24)".
    ASSERT_TRUE(one->set_sensor("present_input_voltage", 119));
    ASSERT_TRUE(two->set_sensor("present_temperature", 36));
    b.add_device(std::move(two));
    b.add_device(std::move(one));
    const Bytes bulk_read = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0D, 0x00, 0x92, 0x01, 0x90, 0x00,
                             0x02, 0x00, 0x02, 0x92, 0x00, 0x01, 0x00, 0x1A, 0x05};
    const Bytes expected = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x06, 0x00, 0x55, 0x00, 0x77, 0x00, 0xC3, 0x69,
                            0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x05, 0x00, 0x55, 0x00, 0x24, 0x8B, 0xA9};
    EXPECT_EQ(round_trip(b, bulk_read), expected);
}

TEST(Dxl2Servo, BroadcastPingIsAnsweredByEveryServoInIdOrder) {
    for (const bool timed : {false, true}) {
        SCOPED_TRACE(timed ? "timed" : "untimed");
        Bus b = bus(timed);
        for (uint8_t id : {7, 3, 5}) b.add_device(std::make_unique<Dxl2Servo>(xm430(), id, 1'000'000, 0, timed));
        const Bytes got = round_trip(b, dxl2::ping(dxl2::kBroadcastId), 200'000'000);
        // Three PING statuses of 14 bytes: model number 1020 (0x03FC), then the firmware.
        ASSERT_EQ(got.size(), 3u * 14);
        std::vector<int> ids;
        for (size_t at = 0; at < got.size(); at += 14) {
            const auto r = dxl2::parse_packet(std::span(got).subspan(at, 14));
            ASSERT_EQ(r.status, dxl2::ParseStatus::ok);
            ids.push_back(r.frame.id);
            EXPECT_EQ(r.frame.params[1] | (r.frame.params[2] << 8), 1020);
        }
        EXPECT_EQ(ids, (std::vector<int>{3, 5, 7}));
        EXPECT_EQ(b.stats().collisions, 0);
    }
}

// Return Delay Time (9): 2 us per unit (control_table_return_delay_time.md), counted from the
// request's last byte. At 1 Mbit/s a byte takes 10 us: a PING (10 bytes) ends 100 us after it
// starts, and the status's first byte 10 us after the delay. Default 250: 500 us, so the first
// byte is in at 610 us; written 10 (20 us): at 130 us.
TEST(Dxl2Servo, StatusWaitsTheReturnDelayAfterTheRequest) {
    Bus b = bus(true);
    b.add_device(std::make_unique<Dxl2Servo>(xm430(), 1, 1'000'000, 0, true));
    const auto first_reply_byte_after = [&](const Bytes& request) {
        const Nanos t0 = b.now();
        b.host_send(request, t0);
        b.run_until(t0 + 20'000'000);
        const Nanos in = b.next_host_rx() - t0;
        Bytes drained;
        b.take_host_rx(b.now(), drained);
        return in;
    };
    EXPECT_NEAR(first_reply_byte_after(dxl2::ping(1)), 610'000, 1'000);
    first_reply_byte_after(write(1, "return_delay_time", 10));
    EXPECT_NEAR(first_reply_byte_after(dxl2::ping(1)), 130'000, 1'000);
}

TEST(Dxl2Servo, FastSyncReadIsOneCombinedReplyWithRunningCrcs) {
    for (const bool timed : {false, true}) {
        SCOPED_TRACE(timed ? "timed" : "untimed");
        Bus b = bus(timed);
        const std::vector<std::pair<uint8_t, int>> servos = {{4, 1000}, {2, 3000}, {9, 77}};
        for (auto [id, pos] : servos) b.add_device(std::make_unique<Dxl2Servo>(xm430(), id, 1'000'000, pos, timed));
        const uint8_t ids[] = {2, 9, 4};
        const Bytes got = round_trip(b, dxl2::sync_read(132, 4, ids, true));
        // The same reply built whole by the codec (which DynamixelSDK's parser agrees with).
        const std::vector<dxl2::Reply> want = {{2, 0, dxl2::value_bytes(3000, 4)},
                                               {9, 0, dxl2::value_bytes(77, 4)},
                                               {4, 0, dxl2::value_bytes(1000, 4)}};
        EXPECT_EQ(got, dxl2::fast_read_reply(want));
        const auto r = dxl2::parse_packet(got);
        EXPECT_EQ(r.status, dxl2::ParseStatus::ok);
    }
}

TEST(Dxl2Servo, BackToBackFastReadsAreEachAnsweredWhole) {
    // A control loop asks again as soon as a reply is in: DynamixelSDK's GroupFastSyncRead, 2 ms
    // apart here, well inside the 5 ms after which a servo drops a packet it heard only part of.
    // A servo does not hear its own slot on the line, yet must know where the combined reply
    // ends: else the next request's first bytes complete it in its parser and that request is
    // lost to it (found by scripts/sdk-check: every second FAST_SYNC_READ had only its first slot).
    for (const bool timed : {false, true}) {
        SCOPED_TRACE(timed ? "timed" : "untimed");
        Bus b = bus(timed);
        const std::vector<std::pair<uint8_t, int>> servos = {{1, 1111}, {2, 1222}, {3, 1333}};
        for (auto [id, pos] : servos) b.add_device(std::make_unique<Dxl2Servo>(xm430(), id, 1'000'000, pos, timed));
        const uint8_t ids[] = {1, 2, 3};
        const std::vector<dxl2::Reply> want = {{1, 0, dxl2::value_bytes(1111, 4)},
                                               {2, 0, dxl2::value_bytes(1222, 4)},
                                               {3, 0, dxl2::value_bytes(1333, 4)}};
        // Timed: request 19 bytes + reply 32 bytes at 10 us each, after id 1's 500 us return
        // delay, is about 1 ms of the 2 ms.
        for (int cycle = 0; cycle < 4; ++cycle) {
            SCOPED_TRACE(cycle);
            EXPECT_EQ(round_trip(b, dxl2::sync_read(132, 4, ids, true), 2'000'000), dxl2::fast_read_reply(want));
        }
    }
}

TEST(Dxl2Servo, AFastReadWhoseFirstServoIsMissingGetsNoSlotEvenOnARetry) {
    for (const bool timed : {false, true}) {
        SCOPED_TRACE(timed ? "timed" : "untimed");
        Bus b = bus(timed);
        b.add_device(std::make_unique<Dxl2Servo>(xm430(), 2, 1'000'000, 0, timed));
        const uint8_t ids[] = {1, 2};
        // 16 bytes: as many as id 2 waits to hear before its slot (header 8 + id 1's slot 8), so
        // the retry must not be taken for id 1's part of the reply.
        const Bytes request = dxl2::sync_read(132, 4, ids, true);
        ASSERT_EQ(request.size(), 16u);
        EXPECT_TRUE(round_trip(b, request).empty());
        EXPECT_TRUE(round_trip(b, request).empty());
        EXPECT_EQ(error_of(round_trip(b, dxl2::ping(2))), 0);
    }
}

TEST(Dxl2Servo, AServoMissingFromASyncReadStopsTheServosAfterIt) {
    Bus b = bus(true);
    b.add_device(servo(1));
    b.add_device(servo(3));
    const uint8_t ids[] = {1, 2, 3};
    const Bytes got = round_trip(b, dxl2::sync_read(132, 4, ids));
    EXPECT_EQ(got.size(), 15u);  // only id 1's status; id 3 waits for id 2's, which never comes
    // The next request is answered as usual: nobody is left waiting.
    EXPECT_EQ(error_of(round_trip(b, dxl2::ping(3))), 0);
}

// ---- the control table's checks (protocol2.md: Error; the X-series control table) ----------

TEST(Dxl2Servo, EepromIsLockedWhileTorqueIsOn) {
    auto s = servo(1);
    EXPECT_EQ(error_of(ask(*s, write(1, "operating_mode", 1))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    EXPECT_EQ(error_of(ask(*s, write(1, "operating_mode", 3))), kAccessError);
    EXPECT_EQ(s->value("operating_mode"), 1);
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 0))), 0);
    EXPECT_EQ(error_of(ask(*s, write(1, "operating_mode", 3))), 0);
}

TEST(Dxl2Servo, WritesAreCheckedWholeAgainstTheTable) {
    auto s = servo(1);
    // Two bytes of the 4-byte Goal Position: the data length error.
    EXPECT_EQ(error_of(ask(*s, dxl2::write(1, 116, Bytes{0x00, 0x02}))), kDataLength);
    // Read-only Present Position, and an address with no register (gap 150..167).
    EXPECT_EQ(error_of(ask(*s, dxl2::write(1, 132, dxl2::value_bytes(5, 4)))), kAccessError);
    EXPECT_EQ(error_of(ask(*s, dxl2::write(1, 150, Bytes{1}))), kAccessError);
    // Temperature Limit 0 ~ 100; Operating Mode 2 is no mode of the page.
    EXPECT_EQ(error_of(ask(*s, write(1, "temperature_limit", 101))), kDataRange);
    EXPECT_EQ(error_of(ask(*s, write(1, "operating_mode", 2))), kDataRange);
    EXPECT_EQ(s->value("temperature_limit"), 80);
}

TEST(Dxl2Servo, GoalsBeyondTheirLimitRegistersGetTheDataLimitError) {
    auto s = servo(1, 2000);
    ASSERT_EQ(error_of(ask(*s, write(1, "max_position_limit", 3000))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    EXPECT_EQ(error_of(ask(*s, write(1, "goal_position", 3001))), kDataLimit);
    EXPECT_EQ(error_of(ask(*s, write(1, "goal_position", 3000))), 0);
    // Velocity Limit 350 (initial value) bounds Goal Velocity: +-350.
    EXPECT_EQ(error_of(ask(*s, write(1, "goal_velocity", -351))), kDataLimit);
    EXPECT_EQ(error_of(ask(*s, write(1, "goal_velocity", -350))), 0);
    // Extended position mode (4): the position limits do not apply.
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 0))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "operating_mode", 4))), 0);
    EXPECT_EQ(error_of(ask(*s, write(1, "goal_position", 10000))), 0);
}

TEST(Dxl2Servo, StatusReturnLevelDecidesWhatIsAnswered) {
    auto s = servo(1);
    ASSERT_EQ(error_of(ask(*s, write(1, "status_return_level", 1))), 0);  // answered at the old level
    EXPECT_TRUE(ask(*s, write(1, "led", 1)).empty());
    EXPECT_EQ(s->value("led"), 1);
    EXPECT_EQ(error_of(ask(*s, dxl2::read(1, 65, 1))), 0);
    EXPECT_TRUE(ask(*s, write(1, "status_return_level", 0)).empty());
    EXPECT_TRUE(ask(*s, dxl2::read(1, 65, 1)).empty());
    EXPECT_EQ(error_of(ask(*s, dxl2::ping(1))), 0);  // PING at any level
    // A broadcast WRITE is carried out and never answered.
    auto t = servo(2);
    EXPECT_TRUE(ask(*t, write(dxl2::kBroadcastId, "led", 1)).empty());
    EXPECT_EQ(t->value("led"), 1);
}

TEST(Dxl2Servo, IndirectDataReadsAndWritesItsTarget) {
    auto s = servo(1);
    // e-manual example 1: Indirect Address 1 (168) = 65 (LED); Indirect Data 1 (224) = 1 lights it.
    ASSERT_EQ(error_of(ask(*s, write(1, "indirect_address_1", 65))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "indirect_data_1", 1))), 0);
    EXPECT_EQ(s->value("led"), 1);
    // Example 2: Goal Position (116..119) through Indirect Data 2..5 (225..228).
    for (int i = 0; i < 4; ++i)
        ASSERT_EQ(error_of(ask(*s, write(1, ("indirect_address_" + std::to_string(2 + i)).c_str(), 116 + i))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    ASSERT_EQ(error_of(ask(*s, dxl2::write(1, 225, dxl2::value_bytes(1024, 4)))), 0);
    EXPECT_EQ(s->value("goal_position"), 1024);
    // Part of the target through indirect data is part of a register: the data length error.
    EXPECT_EQ(error_of(ask(*s, dxl2::write(1, 225, Bytes{1, 2}))), kDataLength);
    const auto r = dxl2::parse_packet(ask(*s, dxl2::read(1, 224, 5)));
    ASSERT_EQ(r.status, dxl2::ParseStatus::ok);
    EXPECT_EQ(r.frame.params, (Bytes{0, 1, 0x00, 0x04, 0x00, 0x00}));  // error, LED, 1024
}

TEST(Dxl2Servo, ANewBaudRateTakesEffectAfterItsStatus) {
    Bus b = bus(true);
    b.add_device(servo(1));
    ASSERT_EQ(b.device(0).line_rate(), 1'000'000);
    // Value 1 is 57,600 bps (_includes/en/dxl/control_table_baudrate_2.md): the status comes at the old rate.
    EXPECT_EQ(error_of(round_trip(b, write(1, "baud_rate", 1))), 0);
    EXPECT_EQ(b.device(0).line_rate(), 57'600);
    EXPECT_TRUE(round_trip(b, dxl2::ping(1)).empty());  // the host still at 1 Mbps
    b.set_host_rate(57'600);
    EXPECT_EQ(error_of(round_trip(b, dxl2::ping(1), 100'000'000)), 0);
}

TEST(Dxl2Servo, FactoryResetKeepsWhatItsOptionSays) {
    auto s = servo(5);
    ASSERT_EQ(error_of(ask(*s, write(5, "baud_rate", 4))), 0);
    ASSERT_EQ(error_of(ask(*s, write(5, "temperature_limit", 70))), 0);
    EXPECT_EQ(error_of(ask(*s, dxl2::factory_reset(5, dxl2::FactoryResetOption::except_id_and_baud))), 0);
    EXPECT_EQ(s->value("temperature_limit"), 80);
    EXPECT_EQ(s->value("baud_rate"), 4);
    EXPECT_EQ(s->value("id"), 5);
    // A broadcast reset of everything is not carried out.
    EXPECT_TRUE(ask(*s, dxl2::factory_reset(dxl2::kBroadcastId, dxl2::FactoryResetOption::all)).empty());
    EXPECT_EQ(s->value("id"), 5);
    EXPECT_EQ(error_of(ask(*s, dxl2::factory_reset(5, dxl2::FactoryResetOption::all))), 0);
    EXPECT_EQ(s->value("id"), 1);
    EXPECT_EQ(s->value("baud_rate"), 1);  // 57,600 bps, the initial value
}

TEST(Dxl2Servo, OverheatingShutsDownUntilReboot) {
    auto s = servo(1);
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    ASSERT_TRUE(s->set_sensor("present_temperature", 81));  // above Temperature Limit 80
    s->raise_hardware_error(0x04);  // Overheating; the initial Shutdown (52 = 0x34) names it
    EXPECT_EQ(s->value("torque_enable"), 0);
    EXPECT_EQ(error_of(ask(*s, dxl2::ping(1))), kAlert);
    EXPECT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), kAlert);
    EXPECT_EQ(s->value("torque_enable"), 0);  // only REBOOT brings the torque back
    EXPECT_EQ(error_of(ask(*s, dxl2::reboot(1))), kAlert);  // the status goes out before the reboot
    EXPECT_EQ(s->value("hardware_error_status"), 0);
    EXPECT_EQ(s->value("present_temperature"), 81);  // a reboot does not cool the servo
    EXPECT_EQ(s->value("model_number"), 1020);
    EXPECT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    EXPECT_EQ(s->value("torque_enable"), 1);
}

TEST(Dxl2Servo, SecondaryIdExecutesWithoutAnswering) {
    auto s = servo(1);
    ASSERT_EQ(error_of(ask(*s, write(1, "secondary_id", 20))), 0);
    EXPECT_TRUE(ask(*s, write(20, "led", 1)).empty());
    EXPECT_EQ(s->value("led"), 1);
    EXPECT_TRUE(ask(*s, dxl2::factory_reset(20, dxl2::FactoryResetOption::except_id)).empty());
    EXPECT_EQ(s->value("led"), 0);  // carried out: LED back to its initial 0
}

TEST(Dxl2Servo, RegWriteWaitsForAction) {
    auto s = servo(1);
    const registry::Register& led = *xm430().find("led");
    EXPECT_EQ(error_of(ask(*s, dxl2::reg_write(1, led.address, Bytes{1}))), 0);
    EXPECT_EQ(s->value("led"), 0);
    EXPECT_EQ(s->value("registered_instruction"), 1);
    EXPECT_TRUE(ask(*s, dxl2::action(dxl2::kBroadcastId)).empty());
    EXPECT_EQ(s->value("led"), 1);
    EXPECT_EQ(error_of(ask(*s, dxl2::action(1))), 0x02);  // ACTION without REG_WRITE
}

TEST(Dxl2Servo, ClearBringsAMultiTurnPositionIntoOneTurn) {
    auto s = servo(1, 5000);
    EXPECT_EQ(error_of(ask(*s, dxl2::clear_multi_turn(1))), 0);
    EXPECT_EQ(s->value("present_position"), 5000 - 4096);
}

// ---- motion (the velocity profile, control_table_profile_velocity.md) -----------------------

// Distance D, profile speed v, acceleration a: a trapezoid takes D / v + v / a; a step of a
// distance shorter than v^2 / a is a triangle, 2 sqrt(D / a).
TEST(Dxl2Servo, ATrapezoidalProfileTakesTheHandWorkedTime) {
    auto s = servo(1, 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "profile_velocity", 100))), 0);      // 22.9 rpm
    ASSERT_EQ(error_of(ask(*s, write(1, "profile_acceleration", 20))), 0);   // 4,291.54 rev/min^2
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "goal_position", 4000))), 0);
    const double v = 100 * 0.229 / 60 * 4096;         // ticks/s
    const double a = 20 * 214.577 / 3600 * 4096;      // ticks/s^2
    const double expected_s = 4000 / v + v / a;       // 2.893 s
    EXPECT_EQ(s->value("moving"), 0);                 // not started: no time has passed
    auto at = [&](double seconds) { s->advance_to(Nanos(seconds * 1e9)); };
    at(expected_s / 2);
    EXPECT_EQ(s->value("moving"), 1);
    EXPECT_EQ(s->value("moving_status") & 0x30, 0x30);  // trapezoidal profile
    EXPECT_NEAR(double(s->value("present_velocity")), 100, 1);
    // 50 ms before the end the ramp down still has a t^2 / 2 = 6.1 ticks to go.
    at(expected_s - 0.05);
    EXPECT_LT(s->value("present_position"), 3997);
    at(expected_s + 0.01);
    EXPECT_EQ(s->value("present_position"), 4000);
    EXPECT_EQ(s->value("moving"), 0);
    EXPECT_EQ(s->value("moving_status") & 0x01, 0x01);  // in position
}

TEST(Dxl2Servo, VelocityModeTurnsAtTheGoalVelocity) {
    auto s = servo(1, 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "operating_mode", 1))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "torque_enable", 1))), 0);
    ASSERT_EQ(error_of(ask(*s, write(1, "goal_velocity", -200))), 0);
    s->advance_to(2'000'000'000);
    // -200 x 0.229 rpm for 2 s: -1.5267 rev = -6,253 ticks; no ramp (profile acceleration 0).
    EXPECT_NEAR(double(s->value("present_position")), -200 * 0.229 / 60 * 4096 * 2, 2);
    EXPECT_EQ(s->value("present_velocity"), -200);
}

}  // namespace
}  // namespace arm::sim
