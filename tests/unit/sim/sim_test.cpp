// The simulated bus and RX-64 servo against the ROBOTIS e-manual (Protocol 1.0, RX-64 control
// table) and hand-worked timings.
#include <gtest/gtest.h>

#include <cmath>

#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/sim/sim.hpp"
#include "arm/simhost/simhost.hpp"
#include "sim/hand_packet.hpp"

namespace arm::sim {
namespace {

TEST(Rx64, PingRepliesWithEmptyStatus) {
    Rx64Servo s(1, 512, 1000000, false);
    // e-manual example: PING id 1 -> FF FF 01 02 00 FC.
    EXPECT_EQ(ask(s, hand_packet(1, 0x01, {})), (Bytes{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC}));
    EXPECT_TRUE(ask(s, hand_packet(2, 0x01, {})).empty()) << "another id's ping";
    EXPECT_TRUE(ask(s, hand_packet(0xFE, 0x01, {})).empty()) << "broadcast is never answered";
}

TEST(Rx64, ReadsDatasheetDefaults) {
    Rx64Servo s(7, 300, 1000000, false);
    const Bytes r = ask(s, hand_packet(7, 0x02, {0, 24}));  // addresses 0..23: the EEPROM area
    ASSERT_EQ(r.size(), 6u + 24u);
    const auto* p = r.data() + 5;
    EXPECT_EQ(p[0] | (p[1] << 8), 64);  // model number of the RX-64
    EXPECT_EQ(p[3], 7);                 // id
    EXPECT_EQ(p[4], 1);                 // baud register for 1 Mbit/s: 2,000,000 / (1 + 1)
    EXPECT_EQ(p[5], 250);               // return delay 250 × 2 µs
    EXPECT_EQ(p[6] | (p[7] << 8), 0);   // CW angle limit
    EXPECT_EQ(p[8] | (p[9] << 8), 1023);  // CCW angle limit
    EXPECT_EQ(p[16], 2);                // status return level
    EXPECT_EQ(reg16(s, 36), 300);       // present position where it was put
    EXPECT_EQ(s.memory()[24], 0);       // torque off at power-up
}

TEST(Rx64, MovesAtTheMovingSpeed) {
    Rx64Servo s(1, 200, 1000000, false);
    // moving speed 100 = 11.1 rpm = 66.6 deg/s = 66.6 * 1023/300 = 227.1 units/s.
    ask(s, hand_packet(1, 0x03, {32, 100, 0}));
    ask(s, hand_packet(1, 0x03, {30, 0x20, 0x03}));  // goal 800; writing a goal switches torque on
    EXPECT_EQ(s.memory()[24], 1);
    s.advance_to(1'000'000'000);
    EXPECT_NEAR(s.position(), 200 + 66.6 * 1023.0 / 300.0, 1e-6);
    EXPECT_EQ(s.memory()[46], 1) << "moving";
    EXPECT_EQ(reg16(s, 38), 100) << "present speed = moving speed, CCW (bit 10 clear)";
    s.advance_to(3'000'000'000);  // 600 units take 2.64 s
    EXPECT_EQ(reg16(s, 36), 800);
    EXPECT_EQ(s.memory()[46], 0);
    EXPECT_EQ(reg16(s, 38), 0);
    // Back down: bit 10 marks CW (towards smaller positions).
    ask(s, hand_packet(1, 0x03, {30, 0x00, 0x01}), 3'000'000'000);
    s.advance_to(3'100'000'000);
    EXPECT_EQ(reg16(s, 38), 100 | 0x400);
}

TEST(Rx64, SpeedZeroIsFullSpeed) {
    Rx64Servo s(1, 0, 1000000, false);
    ask(s, hand_packet(1, 0x03, {30, 0xFF, 0x03}));
    s.advance_to(100'000'000);
    // The e-manual's no-load speed, 64 rpm (at 18.5 V): 384 deg/s, 38.4° in 0.1 s = 130.9 units.
    // (The thesis's Table 2.1 gives 0.157 s per 60° at 18 V, 382.2 deg/s: 0.5 % slower.)
    EXPECT_NEAR(s.position(), 64 * 6.0 * 0.1 * 1023.0 / 300.0, 1e-6);
}

TEST(Rx64, RegWriteWaitsForAction) {
    Rx64Servo s(1, 512, 1000000, false);
    ask(s, hand_packet(1, 0x04, {30, 0x00, 0x02}));  // REG_WRITE goal 512+0? = 0x200
    EXPECT_EQ(s.memory()[44], 1) << "registered";
    EXPECT_EQ(reg16(s, 30), 512) << "goal unchanged before ACTION";
    EXPECT_EQ(s.memory()[24], 0);
    EXPECT_TRUE(ask(s, hand_packet(0xFE, 0x05, {})).empty()) << "broadcast ACTION: no reply";
    EXPECT_EQ(s.memory()[44], 0);
    EXPECT_EQ(reg16(s, 30), 0x200);
    EXPECT_EQ(s.memory()[24], 1);
    // ACTION without a REG_WRITE: instruction error.
    const Bytes r = ask(s, hand_packet(1, 0x05, {}));
    ASSERT_EQ(r.size(), 6u);
    EXPECT_EQ(r[4], 0x40);
}

TEST(Rx64, ErrorBits) {
    Rx64Servo s(1, 512, 1000000, false);
    ask(s, hand_packet(1, 0x03, {8, 0x58, 0x02}));  // CCW angle limit 600
    Bytes r = ask(s, hand_packet(1, 0x03, {30, 0xBC, 0x02}));  // goal 700 > 600
    ASSERT_EQ(r.size(), 6u);
    EXPECT_EQ(r[4], 0x02) << "angle limit";
    EXPECT_EQ(reg16(s, 30), 512) << "the goal is not taken";
    r = ask(s, hand_packet(1, 0x03, {24, 2}));
    EXPECT_EQ(r[4], 0x08) << "torque_enable 2 is out of range";
    r = ask(s, hand_packet(1, 0x03, {36, 0, 1}));
    EXPECT_EQ(r[4], 0x08) << "present_position is read-only";
    r = ask(s, hand_packet(1, 0x02, {45, 10}));
    EXPECT_EQ(r[4], 0x08) << "read past the table";
    r = ask(s, hand_packet(1, 0x09, {}));
    EXPECT_EQ(r[4], 0x40) << "undefined instruction";
    Bytes bad = hand_packet(1, 0x01, {});
    bad.back() ^= 0x01;
    r = ask(s, bad);
    ASSERT_EQ(r.size(), 6u);
    EXPECT_EQ(r[4], 0x10) << "checksum";
    // Every reply's own checksum holds.
    EXPECT_EQ(r, hand_packet(1, 0x10, {}));
}

TEST(Rx64, StatusReturnLevel) {
    Rx64Servo s(3, 512, 1000000, false);
    EXPECT_EQ(ask(s, hand_packet(3, 0x03, {16, 1})).size(), 6u) << "answered at the level it arrived at (2)";
    EXPECT_TRUE(ask(s, hand_packet(3, 0x03, {25, 1})).empty()) << "level 1: no WRITE status";
    EXPECT_EQ(ask(s, hand_packet(3, 0x02, {25, 1})).size(), 7u) << "level 1 answers READ";
    EXPECT_TRUE(ask(s, hand_packet(3, 0x03, {16, 0})).empty()) << "level 1: no WRITE status";
    EXPECT_TRUE(ask(s, hand_packet(3, 0x02, {25, 1})).empty()) << "level 0: no READ status";
    EXPECT_EQ(ask(s, hand_packet(3, 0x01, {})).size(), 6u) << "PING is always answered";
}

TEST(Rx64, ResetRestoresFactoryTableAndId1) {
    Rx64Servo s(5, 512, 1000000, false);
    ask(s, hand_packet(5, 0x03, {5, 10}));
    const Bytes r = ask(s, hand_packet(5, 0x06, {}));
    EXPECT_EQ(r, hand_packet(5, 0x00, {})) << "answered with the old id";
    EXPECT_EQ(s.memory()[3], 1);
    EXPECT_EQ(s.memory()[5], 250);
    EXPECT_EQ(s.memory()[4], 34) << "factory baud register";
}

TEST(Bus, ReturnDelayAndWireTime) {
    BusOptions o;
    o.baud = 1000000;
    Bus bus(o);
    bus.add_device(std::make_unique<Rx64Servo>(1, 512, o.baud, true));
    const Bytes ping = hand_packet(1, 0x01, {});
    bus.host_send(ping, 0);
    bus.run_until(10'000'000);
    // 6 bytes × 10 µs, the 500 µs return delay, 6 reply bytes × 10 µs: last byte at 620 µs.
    Bytes got;
    bus.take_host_rx(619'999, got);
    EXPECT_EQ(got.size(), 5u);
    bus.take_host_rx(620'000, got);
    EXPECT_EQ(got, (Bytes{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC}));
}

// arm-bus-sim --pace hands a transmission over when next_host_burst_end() is due: that must be
// the last byte's arrival of each transmission in turn (the adapter's echo, then the reply).
TEST(Bus, BurstEndIsTheLastByteOfEachTransmission) {
    BusOptions o;
    o.baud = 1000000;
    o.echo = true;
    Bus bus(o);
    bus.add_device(std::make_unique<Rx64Servo>(1, 512, o.baud, true));
    EXPECT_EQ(bus.next_host_burst_end(), kNever);
    bus.host_send(hand_packet(1, 0x01, {}), 0);
    bus.run_until(10'000'000);
    // Echo: 6 bytes of 10 µs from t = 0; reply: 500 µs return delay after them, 6 bytes more.
    constexpr Nanos byte = 10'000, echo_end = 6 * byte, reply_end = echo_end + 500'000 + 6 * byte;
    EXPECT_EQ(bus.next_host_rx(), byte);
    EXPECT_EQ(bus.next_host_burst_end(), echo_end);
    Bytes got;
    EXPECT_EQ(bus.take_host_rx(3 * byte, got), 3u);
    EXPECT_EQ(bus.next_host_burst_end(), echo_end) << "a partly taken echo still ends at its last byte";
    EXPECT_EQ(bus.take_host_rx(echo_end, got), 3u);
    EXPECT_EQ(bus.next_host_rx(), echo_end + 500'000 + byte);
    EXPECT_EQ(bus.next_host_burst_end(), reply_end);
    EXPECT_EQ(bus.take_host_rx(reply_end - 1, got), 5u);
    EXPECT_EQ(bus.take_host_rx(reply_end, got), 1u);
    EXPECT_EQ(bus.next_host_burst_end(), kNever);
    EXPECT_EQ(got.size(), 12u);
}

TEST(Bus, SyncWriteReachesEveryServo) {
    BusOptions o;
    Bus bus(o);
    for (int id = 1; id <= 3; ++id) bus.add_device(std::make_unique<Rx64Servo>(id, 512, o.baud, true));
    // SYNC_WRITE goal_position: 1 -> 0x100, 3 -> 0x300.
    bus.host_send(hand_packet(0xFE, 0x83, {30, 2, 1, 0x00, 0x01, 3, 0x00, 0x03}), 0);
    bus.run_until(1'000'000);
    Bytes got;
    EXPECT_EQ(bus.take_host_rx(1'000'000, got), 0u) << "SYNC_WRITE is not answered";
    auto& s1 = dynamic_cast<Rx64Servo&>(bus.device(0));
    auto& s2 = dynamic_cast<Rx64Servo&>(bus.device(1));
    auto& s3 = dynamic_cast<Rx64Servo&>(bus.device(2));
    EXPECT_EQ(reg16(s1, 30), 0x100);
    EXPECT_EQ(reg16(s2, 30), 512);
    EXPECT_EQ(reg16(s3, 30), 0x300);
}

// Runs `n` PINGs of id 1 through a bus with faults; returns every reply as received.
std::vector<Bytes> pings(const Faults& f, int n, bool echo = false) {
    BusOptions o;
    o.faults = f;
    o.echo = echo;
    Bus bus(o);
    bus.add_device(std::make_unique<Rx64Servo>(1, 512, o.baud, true));
    bus.add_device(std::make_unique<Rx64Servo>(2, 512, o.baud, true));
    std::vector<Bytes> out;
    Nanos t = 0;
    for (int i = 0; i < n; ++i) {
        bus.host_send(hand_packet(1, 0x01, {}), t);
        t += 10'000'000;
        bus.run_until(t);
        Bytes got;
        bus.take_host_rx(t, got);
        out.push_back(got);
    }
    return out;
}

TEST(Faults, DropCorruptDeadEchoAreReproducible) {
    const Bytes good = {0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC};
    Faults none;
    for (const Bytes& r : pings(none, 5)) EXPECT_EQ(r, good);

    Faults drop;
    drop.drop = 1.0;
    for (const Bytes& r : pings(drop, 5)) EXPECT_TRUE(r.empty());

    Faults corrupt;
    corrupt.corrupt = 1.0;
    for (const Bytes& r : pings(corrupt, 50)) {
        ASSERT_EQ(r.size(), good.size());
        int bits = 0;
        for (size_t i = 0; i < r.size(); ++i) bits += __builtin_popcount(r[i] ^ good[i]);
        EXPECT_EQ(bits, 1) << "exactly one bit flipped";
        EXPECT_NE(dxl::parse_frame(r).status, dxl::ParseStatus::ok) << "never a valid packet";
    }

    Faults dead;
    dead.dead = {1};
    for (const Bytes& r : pings(dead, 3)) EXPECT_TRUE(r.empty());

    Faults half;
    half.drop = 0.5;
    half.seed = 42;
    const auto a = pings(half, 64), b = pings(half, 64);
    EXPECT_EQ(a, b) << "same seed, same faults";
    half.seed = 43;
    EXPECT_NE(a, pings(half, 64)) << "another seed, other faults";
    const long lost = std::count_if(a.begin(), a.end(), [](const Bytes& r) { return r.empty(); });
    EXPECT_GT(lost, 16);
    EXPECT_LT(lost, 48);

    const Bytes ping = hand_packet(1, 0x01, {});
    Bytes echoed = ping;
    echoed.insert(echoed.end(), good.begin(), good.end());
    EXPECT_EQ(pings(none, 1, true).front(), echoed) << "the host's bytes, then the reply";
}

TEST(Faults, DelayHoldsTheReply) {
    BusOptions o;
    o.faults.delay_ns = 3'000'000;
    Bus bus(o);
    bus.add_device(std::make_unique<Rx64Servo>(1, 512, o.baud, true));
    bus.host_send(hand_packet(1, 0x01, {}), 0);
    bus.run_until(3'000'000);
    Bytes got;
    bus.take_host_rx(3'600'000, got);
    EXPECT_TRUE(got.empty());
    bus.run_until(10'000'000);
    bus.take_host_rx(10'000'000, got);
    EXPECT_EQ(got.size(), 6u);
    EXPECT_EQ(bus.next_host_rx(), kNever);
}

TEST(SocatLog, FormatCountsBytesPerDirection) {
    std::string text;
    capture::SocatLog log([&](std::string_view s) { text += s; });
    const Bytes req = {0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}, rep = {0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC};
    log.record(true, req, 0);
    log.record(false, rep, 0);
    log.record(true, req, 0);
    // socat -x: direction, date, time with nanoseconds, length and the byte offsets per direction.
    EXPECT_NE(text.find("length=6 from=0 to=5\n ff ff 01 02 01 fb\n"), std::string::npos);
    EXPECT_NE(text.find("length=6 from=6 to=11\n ff ff 01 02 01 fb\n"), std::string::npos);
    EXPECT_EQ(text[0], '>');
    EXPECT_NE(text.find("\n< "), std::string::npos);
    // A 20-byte chunk: two records, 16 and 4 bytes, offsets running on.
    text.clear();
    std::vector<std::uint8_t> long_chunk(20, 0xAB);
    log.record(false, long_chunk, 0);
    EXPECT_NE(text.find("length=16 from=6 to=21\n"), std::string::npos) << text;
    EXPECT_NE(text.find("length=4 from=22 to=25\n ab ab ab ab\n"), std::string::npos) << text;
}

TEST(ModelBus, AiArmHasSevenServosAtJointZero) {
    std::string error;
    auto m = builtin_model("ai-arm");
    BusOptions o;
    auto bus = make_model_bus(*m, o, error);
    ASSERT_TRUE(bus) << error;
    EXPECT_EQ(bus->device_count(), 7u);
    for (size_t i = 0; i < bus->device_count(); ++i)
        EXPECT_EQ(reg16(dynamic_cast<Rx64Servo&>(bus->device(i)), 36), 512);
}

TEST(ModelBus, DcArmControllersAnswerArmPacketsInOrder) {
    if (!dc_simulation_available()) GTEST_SKIP() << "firmware core not linked";
    std::string error;
    auto m = builtin_model("dc-arm");
    BusOptions o;
    o.baud = m->serial.baud;
    auto bus = make_model_bus(*m, o, error);
    ASSERT_TRUE(bus) << error;
    dc::ArmPacket p;
    p.arm = 1;
    p.count = 3;
    p.joints[0] = {3, dc::Instr::read, 0, 0, 0};
    p.joints[1] = {1, dc::Instr::write, 1, 64, 380};
    p.joints[2] = {2, dc::Instr::read, 0, 0, 0};
    bus->host_send(dc::arm_packet(p), 0);
    bus->run_until(50'000'000);
    Bytes got;
    bus->take_host_rx(50'000'000, got);
    ASSERT_EQ(got.size(), 3u * 8u);
    int order[3] = {3, 1, 2};
    for (int k = 0; k < 3; ++k) {
        auto st = dc::decode_status(std::span(got).subspan(k * 8, 8));
        ASSERT_TRUE(st.ok());
        EXPECT_EQ(st.value.id, order[k]);
    }
    // Joint 1 (415:1, 6700 rpm motor: 96.9 deg/s full) at speed 64 drives 10° in well under 2 s.
    bus->run_until(3'000'000'000LL);
    bus->host_send(dc::joint_read(1), 3'000'000'000LL);
    bus->run_until(3'050'000'000LL);
    got.clear();
    bus->take_host_rx(3'050'000'000LL, got);
    auto st = dc::decode_status(got);
    ASSERT_TRUE(st.ok());
    EXPECT_NEAR(*st.value.position, 380, 1);
}

}  // namespace
}  // namespace arm::sim
