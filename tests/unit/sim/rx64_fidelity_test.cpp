// The simulated RX-64 and its bus behaving as the servo does (issue 12), against the ROBOTIS
// e-manual (RX-64 page and the control-table includes it names) and hand-worked values.
#include <gtest/gtest.h>

#include "arm/sim/sim.hpp"
#include "sim/hand_packet.hpp"

namespace arm::sim {
namespace {

constexpr std::uint8_t kPing = 0x01, kRead = 0x02, kWrite = 0x03, kReset = 0x06;
constexpr std::uint8_t kRangeError = 0x08;  // e-manual, status packet error bit 3

Bus untimed_bus() {
    BusOptions o;
    o.baud = 1'000'000;
    o.timed = false;
    return Bus(o);
}

// Sends `request` from the host and returns every byte the host receives in the next 50 ms.
Bytes round_trip(Bus& bus, const Bytes& request) {
    const Nanos t = bus.now();
    bus.host_send(request, t);
    bus.run_until(t + 50'000'000);
    Bytes got;
    bus.take_host_rx(bus.now(), got);
    return got;
}

Bytes concat(Bytes a, const Bytes& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// Untimed (bytes take no time) and timed (the second request ends within the first one's 500 us
// return delay, so the servo holds two replies at once).
TEST(Rx64Fidelity, EveryRequestOfOneWriteGetsItsReplyInOrder) {
    for (const bool timed : {false, true}) {
        SCOPED_TRACE(timed ? "timed" : "untimed");
        BusOptions o;
        o.baud = 1'000'000;
        o.timed = timed;
        Bus bus(o);
        bus.add_device(std::make_unique<Rx64Servo>(1, 300, o.baud, timed));
        bus.add_device(std::make_unique<Rx64Servo>(2, 700, o.baud, timed));
        // Two READs of present_position (36, 2 bytes) to servo 1, then a PING of servo 2, in one write.
        const Bytes read1 = hand_packet(1, kRead, {36, 2});
        const Bytes got = round_trip(bus, concat(concat(read1, read1), hand_packet(2, kPing, {})));
        // 300 = 0x012C: each READ is answered FF FF 01 04 00 2C 01 CKS; the PING FF FF 02 02 00 FB.
        const Bytes position = hand_packet(1, 0x00, {0x2C, 0x01});
        EXPECT_EQ(got, concat(concat(position, position), hand_packet(2, 0x00, {})));
    }
}

TEST(Rx64Fidelity, LockHoldsTheEepromUntilPowerOff) {
    Rx64Servo s(1, 512, 1'000'000, false);
    EXPECT_EQ(ask(s, hand_packet(1, kWrite, {47, 1}))[4], 0) << "lock 1 is taken";
    EXPECT_EQ(ask(s, hand_packet(1, kWrite, {47, 0}))[4], kRangeError) << "0 does not unlock it";
    EXPECT_EQ(s.memory()[47], 1);
    EXPECT_EQ(ask(s, hand_packet(1, kWrite, {11, 70}))[4], kRangeError) << "EEPROM write refused";
    EXPECT_EQ(s.memory()[11], 80) << "temperature limit kept at its initial value";
    EXPECT_EQ(ask(s, hand_packet(1, kReset, {}))[4], kRangeError) << "RESET rewrites the EEPROM";
    EXPECT_EQ(ask(s, hand_packet(1, kWrite, {25, 1}))[4], 0) << "the RAM area stays writable";
    Rx64Servo powered_again(1, 512, 1'000'000, false);
    EXPECT_EQ(ask(powered_again, hand_packet(1, kWrite, {11, 70}))[4], 0);
}

TEST(Rx64Fidelity, WheelModeSpeedBit10TurnsClockwise) {
    Rx64Servo s(1, 512, 1'000'000, false);
    ask(s, hand_packet(1, kWrite, {6, 0, 0, 0, 0}));  // both angle limits 0: wheel mode
    ask(s, hand_packet(1, kWrite, {24, 1}));          // torque on
    // 1024 + 300: bit 10 = CW, magnitude 300 (e-manual, Moving Speed, wheel mode 0 ~ 2,047).
    EXPECT_EQ(ask(s, hand_packet(1, kWrite, {32, 0x2C, 0x05}))[4], 0);
    s.advance_to(100'000'000);
    EXPECT_LT(s.position(), 512.0) << "CW is towards smaller positions";
    EXPECT_EQ(reg16(s, 38) & 0x400, 0x400) << "present speed carries the CW bit";
    // Joint mode takes 0 ~ 1,023 only.
    Rx64Servo joint(2, 512, 1'000'000, false);
    EXPECT_EQ(ask(joint, hand_packet(2, kWrite, {32, 0x2C, 0x05}))[4], kRangeError);
}

TEST(Rx64Fidelity, ServoAnswersOnlyAtItsBaudRate) {
    Bus bus = untimed_bus();
    bus.add_device(std::make_unique<Rx64Servo>(1, 512, 1'000'000, false));
    const Bytes ping = hand_packet(1, kPing, {});
    const Bytes pong = hand_packet(1, 0x00, {});
    EXPECT_EQ(round_trip(bus, ping), pong) << "1 Mbit/s: register 1";
    // Baud Rate 34: 2,000,000 / 35 = 57,142.9 bit/s. The WRITE is answered at the old rate.
    EXPECT_EQ(round_trip(bus, hand_packet(1, kWrite, {4, 34})), pong);
    EXPECT_TRUE(round_trip(bus, ping).empty()) << "at 1 Mbit/s it no longer hears the host";
    bus.set_host_rate(57'600);  // 0.8 % off 57,142.9: within the e-manual's 3 %
    EXPECT_EQ(round_trip(bus, ping), pong);
    bus.set_host_rate(60'000);  // 5 % off
    EXPECT_TRUE(round_trip(bus, ping).empty());
    // RESET: back to the factory register (34) too, so a host at 1 Mbit/s loses the servo.
    bus.set_host_rate(57'600);
    EXPECT_EQ(round_trip(bus, hand_packet(1, kWrite, {4, 1})), pong);  // 1 Mbit/s again
    bus.set_host_rate(1'000'000);
    EXPECT_EQ(round_trip(bus, hand_packet(1, kReset, {})), pong);
    EXPECT_TRUE(round_trip(bus, ping).empty());
    bus.set_host_rate(57'600);
    EXPECT_EQ(round_trip(bus, ping), pong);
}

TEST(Collision, HandWorkedBytes) {
    // FF and FF one bit later, wired AND: the second start bit pulls the first data bit to 0.
    // Bit times 0..10: line 0 0 1 1 1 1 1 1 1 1 1, read as start, data 0 1 1 1 1 1 1 1 = 0xFE.
    const std::vector<Bytes> ff = {{0xFF}, {0xFF}};
    EXPECT_EQ(collide(ff), (Bytes{0xFE}));
    // 00 and 00 one bit later: line 0 for bit times 0..9, 1 from 10 (A's stop bit is B's last
    // data bit). Read: start, data 0 x8 = 0x00, stop at bit time 9 reads 0 (framing error), then
    // bit time 10 is idle: one byte.
    const std::vector<Bytes> zeros = {{0x00}, {0x00}};
    EXPECT_EQ(collide(zeros), (Bytes{0x00}));
    const std::vector<Bytes> one = {{0x12, 0x34}};
    EXPECT_EQ(collide(one), (Bytes{0x12, 0x34})) << "a lone transmission is unchanged";
}

// Two servos with one ID (servo 2 given ID 1): both answer, the replies collide, and the host
// gets bytes that are no valid status packet; servo 3 is still served. Timed, so that the run
// ends even where the servos would keep answering each other.
TEST(Rx64Fidelity, DuplicateIdsCollideAndTheOthersAreStillServed) {
    BusOptions o;
    o.baud = 1'000'000;
    Bus bus(o);
    for (std::uint8_t id : {1, 2, 3}) bus.add_device(std::make_unique<Rx64Servo>(id, 512, o.baud, true));
    EXPECT_EQ(round_trip(bus, hand_packet(2, kWrite, {3, 1})), hand_packet(2, 0x00, {}));
    const Bytes got = round_trip(bus, hand_packet(1, kPing, {}));
    EXPECT_EQ(bus.stats().collisions, 1);
    EXPECT_EQ(bus.stats().replies, 2 + 1) << "the two colliding replies, after the ID write's";
    // FF FF 01 02 00 FC with itself one bit later, wired AND, worked bit by bit: every start bit
    // of the later copy clears bit 0 of the earlier byte (FF -> FE, 01 -> 00, FC -> F8), and 02
    // and 00 read 00. No FF FF header: the host sees junk, not a status packet.
    EXPECT_EQ(got, (Bytes{0xFE, 0xFE, 0x00, 0x00, 0x00, 0xF8}));
    EXPECT_EQ(round_trip(bus, hand_packet(3, kPing, {})), hand_packet(3, 0x00, {}));
}

}  // namespace
}  // namespace arm::sim
