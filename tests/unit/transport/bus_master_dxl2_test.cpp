// The bus master speaking Protocol 2.0: the replies each instruction calls for (sizes worked by
// hand from the status layout of the ROBOTIS e-manual, docs/en/dxl/protocol2.md), the status
// return level tracked per servo from the registry, and whole transactions against the simulated
// X-series servos (lib/include/arm/sim/dxl2_servo.hpp) and a scripted fake.
#include <gtest/gtest.h>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"
#include "arm/transport/bus_master.hpp"
#include "transport/scripted_transport.hpp"

namespace arm {
namespace {

using Bytes = std::vector<std::uint8_t>;

const registry::ServoModel& xm430() { return *registry::find_servo("XM430-W350"); }

// XM430-W350 (docs/en/dxl/x/xm430-w350.md): Present Position(132, 4 bytes), Present
// Velocity(128, 4), Present Current(126, 2), Status Return Level(68), ID(7), Goal Position(116).
constexpr std::uint16_t kPresentPosition = 132, kPresentCurrent = 126, kLevel = 68, kId = 7;

BusMasterOptions options2(int retries = 2) {
    BusMasterOptions o;
    o.protocol = Protocol::dynamixel2;
    o.timing.baud = 1000000;
    o.timing.return_delay_us = 500;  // Return Delay Time 250 x 2 us, the XM430's initial value
    o.timing.latency_ms = 1;
    o.retries = retries;
    o.servo_model = &xm430();
    return o;
}

Bytes one_byte(std::uint8_t v) { return Bytes{v}; }

// ---- the replies each instruction calls for ---------------------------------------------------

// A status of n data bytes is 11 + n bytes unstuffed: FF FF FD 00, ID, LEN(2), 55, ERR, data, CRC(2).
TEST(Dxl2Expected, UnicastInstructionsCallForOneStatusOfTheirShape) {
    ScriptedTransport fake;
    BusMaster m(fake, options2());
    const auto one = [&](const Bytes& packet) {
        const auto e = m.expected_replies(packet);
        EXPECT_EQ(e.size(), 1u) << "one status";
        return e.empty() ? ExpectedReply{} : e[0];
    };
    // PING: model number (2) and firmware version (1): 11 + 3 = 14 bytes.
    EXPECT_EQ(one(dxl2::ping(1)).size, 14u);
    EXPECT_EQ(one(dxl2::ping(1)).id, 1);
    // READ of 4 bytes: 11 + 4 = 15; stuffing can add one FD per three bytes of INST, ERR and data:
    // (2 + 4) / 3 = 2 (55 00 FF FF FD FF: FF FF FD once; data FF FF FD FF FF FD would need 8).
    const ExpectedReply rd = one(dxl2::read(3, kPresentPosition, 4));
    EXPECT_EQ(rd.id, 3);
    EXPECT_EQ(rd.size, 15u);
    EXPECT_EQ(rd.stuffing_margin, 2u);
    // Everything else: a status without data, 11 bytes.
    const Bytes data = {0x00, 0x02, 0x00, 0x00};
    for (const Bytes& p : {dxl2::write(2, 116, data), dxl2::reg_write(2, 116, data), dxl2::action(2),
                           dxl2::reboot(2), dxl2::factory_reset(2, dxl2::FactoryResetOption::except_id),
                           dxl2::clear_multi_turn(2), dxl2::control_table_backup(2, dxl2::BackupOperation::store)}) {
        const ExpectedReply e = one(p);
        EXPECT_EQ(e.id, 2);
        EXPECT_EQ(e.size, 11u);
    }
}

TEST(Dxl2Expected, MultiServoReadsAndBroadcasts) {
    ScriptedTransport fake;
    BusMaster m(fake, options2());
    const std::uint8_t ids[] = {1, 2, 3};
    // SYNC_READ: one 15-byte status per servo, in request order.
    const auto sync = m.expected_replies(dxl2::sync_read(kPresentPosition, 4, ids));
    ASSERT_EQ(sync.size(), 3u);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(sync[k].id, ids[k]);
        EXPECT_EQ(sync[k].size, 15u);
    }
    // BULK_READ of 4 bytes from 2 and 2 bytes from 1: 15 then 13 bytes, in that order.
    const dxl2::BulkReadEntry bulk[] = {{2, kPresentPosition, 4}, {1, kPresentCurrent, 2}};
    const auto b = m.expected_replies(dxl2::bulk_read(bulk));
    ASSERT_EQ(b.size(), 2u);
    EXPECT_EQ(b[0].id, 2);
    EXPECT_EQ(b[0].size, 15u);
    EXPECT_EQ(b[1].id, 1);
    EXPECT_EQ(b[1].size, 13u);
    // FAST_SYNC_READ of 4 bytes from 3 servos: one reply from the broadcast id, 8 bytes of head
    // (header, id, LEN, INST) and per servo ERR, ID, 4 data bytes, CRC: 8 + 3 x 8 = 32 bytes,
    // never stuffed. The reply the codec builds for it has that size too.
    const auto fast = m.expected_replies(dxl2::sync_read(kPresentPosition, 4, ids, true));
    ASSERT_EQ(fast.size(), 1u);
    EXPECT_EQ(fast[0].id, dxl2::kBroadcastId);
    EXPECT_EQ(fast[0].size, 32u);
    EXPECT_EQ(fast[0].stuffing_margin, 0u);
    ASSERT_EQ(fast[0].slots.size(), 3u);
    EXPECT_EQ(fast[0].slots[2].id, 3);
    const dxl2::Reply r[] = {{1, 0, Bytes(4)}, {2, 0, Bytes(4)}, {3, 0, Bytes(4)}};
    EXPECT_EQ(dxl2::fast_read_reply(r).size(), 32u);
    // FAST_BULK_READ of 4 + 2 bytes: 8 + 8 + 6 = 22.
    const auto fb = m.expected_replies(dxl2::bulk_read(bulk, true));
    ASSERT_EQ(fb.size(), 1u);
    EXPECT_EQ(fb[0].size, 22u);
    // Broadcast PING: every servo that answers, 14 bytes each.
    const auto ping = m.expected_replies(dxl2::ping(dxl2::kBroadcastId));
    ASSERT_EQ(ping.size(), 1u);
    EXPECT_TRUE(ping[0].every_id);
    EXPECT_EQ(ping[0].size, 14u);
    // Broadcast writes and SYNC/BULK_WRITE: none.
    const dxl2::SyncWriteEntry sw[] = {{1, {0, 2, 0, 0}}, {2, {0, 2, 0, 0}}};
    const dxl2::BulkWriteEntry bw[] = {{1, 116, {0, 2, 0, 0}}};
    for (const Bytes& p : {dxl2::sync_write(116, 4, sw), dxl2::bulk_write(bw), dxl2::write(dxl2::kBroadcastId, 65, one_byte(1)),
                           dxl2::reboot(dxl2::kBroadcastId), dxl2::action(dxl2::kBroadcastId)})
        EXPECT_TRUE(m.expected_replies(p).empty());
    // A multi-servo read addressed to one id is not carried out; a status is no request.
    Bytes unicast_sync = dxl2::packet(1, dxl2::Instruction::sync_read, Bytes{0x84, 0x00, 0x04, 0x00, 0x01});
    EXPECT_TRUE(m.expected_replies(unicast_sync).empty());
    EXPECT_TRUE(m.expected_replies(dxl2::status(1, 0)).empty());
}

// ---- the status return level, per servo, from the registry ----------------------------------

// Status Return Level (xm430-w350.md, address 68): 0 answers PING only, 1 PING and READ, 2 all.
TEST(Dxl2Level, TrackedFromTheWritesPerServoAndModel) {
    ScriptedTransport fake;  // answers nothing: only what the master expects matters here
    BusMaster m(fake, options2(0));
    const std::uint8_t both[] = {1, 2};
    EXPECT_EQ(m.status_return_level(1), 2) << "the XM430's initial value";
    ASSERT_EQ(m.send(dxl2::write(1, kLevel, one_byte(1))).status, TransactionStatus::no_reply)
        << "at level 2 the WRITE is answered: the fake's silence is no reply";
    EXPECT_EQ(m.status_return_level(1), 2) << "a write that was not answered changed nothing";
    m.set_servo_model(1, xm430());
    fake.responder = [](std::span<const std::uint8_t> req, int) { return dxl2::status(req[4], 0); };
    ASSERT_EQ(m.send(dxl2::write(1, kLevel, one_byte(1))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(1), 1);
    EXPECT_TRUE(m.expected_replies(dxl2::write(1, 65, one_byte(1))).empty());
    EXPECT_EQ(m.expected_replies(dxl2::read(1, kPresentPosition, 4)).size(), 1u);
    EXPECT_EQ(m.expected_replies(dxl2::sync_read(kPresentPosition, 4, both)).size(), 2u);
    // Level 0 (the WRITE is not answered at level 1): only PING.
    fake.responder = nullptr;
    ASSERT_EQ(m.send(dxl2::write(1, kLevel, one_byte(0))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(1), 0);
    EXPECT_TRUE(m.expected_replies(dxl2::read(1, kPresentPosition, 4)).empty());
    EXPECT_EQ(m.expected_replies(dxl2::ping(1)).size(), 1u);
    EXPECT_TRUE(m.expected_replies(dxl2::sync_read(kPresentPosition, 4, both)).empty())
        << "servo 1 stays silent, and servo 2 answers only after servo 1's status";
    const std::uint8_t two_first[] = {2, 1};
    const auto sync = m.expected_replies(dxl2::sync_read(kPresentPosition, 4, two_first));
    ASSERT_EQ(sync.size(), 1u) << "servo 2 answers first, then servo 1 stays silent";
    EXPECT_EQ(sync[0].id, 2);
    EXPECT_TRUE(m.expected_replies(dxl2::sync_read(kPresentPosition, 4, both, true)).empty())
        << "a combined reply cannot be whole without servo 1";
    EXPECT_EQ(m.status_return_level(2), 2) << "other servos keep theirs";
    // REBOOT puts the RAM area, the level among it, back to its initial value.
    ASSERT_EQ(m.send(dxl2::reboot(1)).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(1), 2);
}

TEST(Dxl2Level, TheModelSaysWhereTheRegisterIs) {
    // XL-320 (docs/en/dxl/x/xl320.md): Status Return Level at 17, not 68.
    const registry::ServoModel& xl320 = *registry::find_servo("XL-320");
    ASSERT_EQ(xl320.find("status_return_level")->address, 17);
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t> req, int) { return dxl2::status(req[4], 0); };
    BusMaster m(fake, options2(0));
    m.set_servo_model(5, xl320);
    ASSERT_EQ(m.send(dxl2::write(5, kLevel, one_byte(0))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(5), 2) << "68 is another register on the XL-320";
    ASSERT_EQ(m.send(dxl2::write(5, 17, one_byte(1))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(5), 1);
    // A SYNC_WRITE and a REG_WRITE + ACTION set it too; a refused write (an error number) does not.
    const dxl2::SyncWriteEntry e[] = {{3, {0}}};
    ASSERT_EQ(m.send(dxl2::sync_write(kLevel, 1, e)).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(3), 0);
    ASSERT_EQ(m.send(dxl2::reg_write(4, kLevel, one_byte(1))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(4), 2) << "held until ACTION";
    ASSERT_EQ(m.send(dxl2::action(4)).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(4), 1);
    fake.responder = [](std::span<const std::uint8_t> req, int) { return dxl2::status(req[4], 0x07); };
    ASSERT_EQ(m.send(dxl2::write(6, kLevel, one_byte(0))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(6), 2) << "the access error: not written";
}

TEST(Dxl2Level, ANewIdTakesTheServosStateWithIt) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t> req, int) { return dxl2::status(req[4], 0); };
    BusMaster m(fake, options2(0));
    m.set_servo_model(1, *registry::find_servo("XL-320"));
    ASSERT_EQ(m.send(dxl2::write(1, 17, one_byte(1))).status, TransactionStatus::ok);
    // XL-320 ID at address 3.
    fake.responder = nullptr;  // level 1: the WRITE is not answered
    ASSERT_EQ(m.send(dxl2::write(1, 3, one_byte(9))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(9), 1);
    EXPECT_EQ(m.servo_model(9)->name, "XL-320");
    EXPECT_EQ(m.servo_model(1), &xm430()) << "id 1 is free again: the default model";
}

// ---- transactions against the simulated servos ------------------------------------------------

// XM430-W350 servos on the simulated bus in this process, timed at 1 Mbit/s, each resting at
// raw position 2048 (the middle of its span, servo_bus.hpp).
struct SimulatedServos {
    explicit SimulatedServos(std::vector<int> ids, BusMasterOptions o = options2()) {
        sim::BusOptions bo;
        bo.baud = 1'000'000;
        bus = sim::make_servo_bus({sim::ServoGroup{&xm430(), std::move(ids), 0}}, bo);
        port = sim_transport(*bus, "sim");
        o.servo_model = nullptr;  // learnt from the PINGs where a test needs it
        master.emplace(*port, o);
    }
    std::unique_ptr<sim::Bus> bus;
    std::unique_ptr<Transport> port;
    std::optional<BusMaster> master;
};

std::uint32_t value32(const Bytes& d) { return d.size() == 4 ? d[0] | d[1] << 8 | d[2] << 16 | std::uint32_t(d[3]) << 24 : 0; }

TEST(Dxl2Sim, PingReadAndWriteOneServo) {
    SimulatedServos s({1});
    BusMaster& m = *s.master;
    const TransactionResult p = m.send(dxl2::ping(1));
    ASSERT_EQ(p.status, TransactionStatus::ok) << p.message;
    ASSERT_EQ(p.replies.size(), 1u);
    // Model number 1020 = 0x03FC, little-endian (xm430-w350.md, Model Number(0)).
    EXPECT_EQ(p.replies[0].data[0], 0xFC);
    EXPECT_EQ(p.replies[0].data[1], 0x03);
    EXPECT_EQ(m.servo_model(1), &xm430()) << "learnt from the model number";
    const TransactionResult r = m.send(dxl2::read(1, kPresentPosition, 4));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    EXPECT_EQ(value32(r.replies.at(0).data), 2048u);
    // LED on: answered with a status without data or error.
    const TransactionResult w = m.send(dxl2::write(1, 65, one_byte(1)));
    ASSERT_EQ(w.status, TransactionStatus::ok) << w.message;
    EXPECT_EQ(w.replies.at(0).error, 0);
    EXPECT_TRUE(w.replies.at(0).data.empty());
    // Torque on, then an EEPROM write (Operating Mode, 11): the access error (7), a reply all the same.
    ASSERT_EQ(m.send(dxl2::write(1, 64, one_byte(1))).status, TransactionStatus::ok);
    const TransactionResult e = m.send(dxl2::write(1, 11, one_byte(1)));
    ASSERT_EQ(e.status, TransactionStatus::ok);
    EXPECT_EQ(e.replies.at(0).error, 0x07);
    // A servo that is not there: no reply, retried, named.
    const TransactionResult none = m.send(dxl2::ping(9));
    EXPECT_EQ(none.status, TransactionStatus::no_reply);
    EXPECT_EQ(none.attempts, 3);
    EXPECT_NE(none.message.find("id 9"), std::string::npos) << none.message;
}

TEST(Dxl2Sim, MultiServoReadsComeInRequestOrder) {
    SimulatedServos s({1, 2, 3});
    BusMaster& m = *s.master;
    // Servo 2's LED on, so that the replies differ: a BULK READ of LED from 2 and position from 3.
    ASSERT_EQ(m.send(dxl2::write(2, 65, one_byte(1))).status, TransactionStatus::ok);
    const std::uint8_t order[] = {3, 1, 2};
    const TransactionResult sync = m.send(dxl2::sync_read(kPresentPosition, 4, order));
    ASSERT_EQ(sync.status, TransactionStatus::ok) << sync.message;
    ASSERT_EQ(sync.replies.size(), 3u);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(sync.replies[k].id, order[k]);
        EXPECT_EQ(value32(sync.replies[k].data), 2048u);
    }
    const TransactionResult fast = m.send(dxl2::sync_read(kPresentPosition, 4, order, true));
    ASSERT_EQ(fast.status, TransactionStatus::ok) << fast.message;
    ASSERT_EQ(fast.replies.size(), 3u) << "the combined reply split per servo";
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(fast.replies[k].id, order[k]);
        EXPECT_EQ(value32(fast.replies[k].data), 2048u);
        EXPECT_EQ(fast.replies[k].bytes.size(), 32u) << "each carries the combined packet";
    }
    const dxl2::BulkReadEntry bulk[] = {{2, 65, 1}, {3, kPresentPosition, 4}};
    for (bool f : {false, true}) {
        const TransactionResult b = m.send(dxl2::bulk_read(bulk, f));
        ASSERT_EQ(b.status, TransactionStatus::ok) << b.message;
        // The first try: a fast read before it leaves no servo with half a packet that would
        // swallow the next request.
        EXPECT_EQ(b.attempts, 1);
        ASSERT_EQ(b.replies.size(), 2u);
        EXPECT_EQ(b.replies[0].id, 2);
        EXPECT_EQ(b.replies[0].data, Bytes{1});
        EXPECT_EQ(b.replies[1].id, 3);
        EXPECT_EQ(value32(b.replies[1].data), 2048u);
    }
}

TEST(Dxl2Sim, BroadcastPingCollectsEveryServoInIdOrder) {
    SimulatedServos s({2, 4, 5, 200});
    BusMaster& m = *s.master;
    const Nanos t0 = s.port->now();
    const TransactionResult r = m.send(dxl2::ping(dxl2::kBroadcastId));
    const Nanos took = s.port->now() - t0;
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    ASSERT_EQ(r.replies.size(), 4u);
    EXPECT_EQ(r.replies[0].id, 2);
    EXPECT_EQ(r.replies[1].id, 4);
    EXPECT_EQ(r.replies[2].id, 5);
    EXPECT_EQ(r.replies[3].id, 200) << "195 empty slots after id 5 do not end the collection";
    EXPECT_EQ(r.attempts, 1);
    // The window: 254 x 2 us (the longest Return Delay Time) + 253 slots of 14 bytes at 1 Mbit/s
    // (253 x 140 us = 35.42 ms) + the 1 ms margin; servo 200 answers after 500 us and 200 slots
    // (28.5 ms), well inside it.
    EXPECT_EQ(m.broadcast_quiet_ns(), 508'000 + 35'420'000 + 1'000'000);
    EXPECT_LE(took, r.round_trip_ns + m.broadcast_quiet_ns() + 50'000);
    for (const Reply& rep : r.replies) EXPECT_EQ(m.servo_model(rep.id), &xm430());
    SimulatedServos empty({});
    const TransactionResult none = empty.master->send(dxl2::ping(dxl2::kBroadcastId));
    EXPECT_EQ(none.status, TransactionStatus::no_reply);
    EXPECT_NE(none.message.find("any servo"), std::string::npos) << none.message;
}

TEST(Dxl2Sim, StatusReturnLevelIsHonouredOnTheLine) {
    SimulatedServos s({1, 2});
    BusMaster& m = *s.master;
    ASSERT_EQ(m.send(dxl2::ping(1)).status, TransactionStatus::ok);  // learns the model
    ASSERT_EQ(m.send(dxl2::write(1, kLevel, one_byte(0))).status, TransactionStatus::ok);
    // Level 0: the master does not wait for the READ's status that the servo does not send, and
    // the servo indeed sends none (a reply would be left as stale input, seen by no one).
    const TransactionResult r = m.send(dxl2::read(1, kPresentPosition, 4));
    EXPECT_EQ(r.status, TransactionStatus::ok);
    EXPECT_TRUE(r.replies.empty());
    EXPECT_EQ(r.attempts, 1);
    const std::uint8_t both[] = {1, 2};
    const TransactionResult sync = m.send(dxl2::sync_read(kPresentPosition, 4, both));
    ASSERT_EQ(sync.status, TransactionStatus::ok) << sync.message;
    ASSERT_EQ(sync.replies.size(), 0u) << "servo 2 waits for servo 1's status, which never comes";
    EXPECT_EQ(m.send(dxl2::ping(1)).status, TransactionStatus::ok) << "PING is answered at level 0";
    // The id moves: servo 1 becomes 7 and keeps level 0 there.
    ASSERT_EQ(m.send(dxl2::write(1, kId, one_byte(7))).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(7), 0);
    EXPECT_EQ(m.send(dxl2::ping(7)).status, TransactionStatus::ok);
}

// ---- what is taken as a reply ---------------------------------------------------------------

// A status whose data holds FF FF FD is stuffed on the wire (one FD more): FF FF FD 00 01 09 00
// 55 00 FF FF FD FD 00 CRC CRC, 16 bytes for the 15 of its shape; the data comes back unstuffed.
TEST(Dxl2Shape, AStuffedStatusIsTakenWithItsDataUnstuffed) {
    const Bytes data = {0xFF, 0xFF, 0xFD, 0x00};
    const Bytes stuffed = dxl2::status(1, 0, data);
    ASSERT_EQ(stuffed.size(), 16u);
    ASSERT_EQ(stuffed[12], 0xFD);
    ScriptedTransport fake;
    fake.responder = [&](std::span<const std::uint8_t>, int) { return stuffed; };
    BusMaster m(fake, options2(0));
    const TransactionResult r = m.send(dxl2::read(1, kPresentPosition, 4));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    EXPECT_EQ(r.replies.at(0).data, data);
    EXPECT_EQ(r.replies.at(0).bytes, stuffed);
}

TEST(Dxl2Shape, WrongIdSizeOrCrcIsNeverAReply) {
    const Bytes right = dxl2::status(1, 0, Bytes{0x00, 0x08, 0x00, 0x00});
    Bytes bad_crc = right;
    bad_crc[9] ^= 0x01;
    const std::vector<Bytes> wrong = {dxl2::status(2, 0, Bytes{0x00, 0x08, 0x00, 0x00}),  // another id
                                      dxl2::status(1, 0, Bytes{0x00, 0x08}),              // 2 bytes for 4
                                      bad_crc, dxl2::status(1, 0x03)};                     // CRC error status
    for (size_t i = 0; i < wrong.size(); ++i) {
        ScriptedTransport fake;
        fake.responder = [&](std::span<const std::uint8_t>, int attempt) { return attempt == 0 ? wrong[i] : right; };
        BusMaster m(fake, options2(1));
        const TransactionResult r = m.send(dxl2::read(1, kPresentPosition, 4));
        ASSERT_EQ(r.status, TransactionStatus::ok) << i << ": " << r.message;
        EXPECT_EQ(r.attempts, 2) << i;
        EXPECT_EQ(r.corrupt, 1) << i;
        EXPECT_EQ(r.replies.at(0).bytes, right) << i;
        EXPECT_EQ(r.request_corrupt, i == 3 ? 1 : 0) << i;
    }
    // An access error without data is the servo's answer, not a wrong shape.
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t>, int) { return dxl2::status(1, 0x07); };
    BusMaster m(fake, options2(0));
    const TransactionResult r = m.send(dxl2::read(1, 1000, 4));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    EXPECT_EQ(r.replies.at(0).error, 0x07);
}

TEST(Dxl2Shape, AFastReplyMustHoldTheSlotsInRequestOrder) {
    const std::uint8_t ids[] = {1, 2};
    const dxl2::Reply swapped[] = {{2, 0, Bytes(4)}, {1, 0, Bytes(4)}};
    const dxl2::Reply right[] = {{1, 0, Bytes{1, 0, 0, 0}}, {2, 0x80, Bytes{2, 0, 0, 0}}};
    ScriptedTransport fake;
    fake.responder = [&](std::span<const std::uint8_t>, int attempt) {
        return attempt == 0 ? dxl2::fast_read_reply(swapped) : dxl2::fast_read_reply(right);
    };
    BusMaster m(fake, options2(1));
    const TransactionResult r = m.send(dxl2::sync_read(kPresentPosition, 4, ids, true));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    EXPECT_EQ(r.attempts, 2);
    EXPECT_EQ(r.wrong_shape, 1);
    ASSERT_EQ(r.replies.size(), 2u);
    EXPECT_EQ(value32(r.replies[0].data), 1u);
    EXPECT_EQ(r.replies[1].error, 0x80) << "servo 2's alert bit";
    // None at all: the message names the combined reply and its ids.
    fake.responder = nullptr;
    const TransactionResult none = m.send(dxl2::sync_read(kPresentPosition, 4, ids, true));
    EXPECT_EQ(none.status, TransactionStatus::no_reply);
    EXPECT_NE(none.message.find("combined fast-read reply of ids 1 2"), std::string::npos) << none.message;
}

TEST(Dxl2Shape, DroppedRepliesAreRetriedOnTheSimulatedBus) {
    sim::BusOptions bo;
    bo.baud = 1'000'000;
    // A combined reply needs all three slots: at 15 % a slot, 61 % of the attempts get it whole.
    bo.faults.drop = 0.15;
    bo.faults.seed = 11;
    auto bus = sim::make_servo_bus({sim::ServoGroup{&xm430(), {1, 2, 3}, 0}}, bo);
    auto port = sim_transport(*bus, "sim");
    BusMasterOptions o = options2(10);
    BusMaster m(*port, o);
    int retried = 0;
    const std::uint8_t ids[] = {1, 2, 3};
    for (int i = 0; i < 30; ++i) {
        const TransactionResult r = m.send(dxl2::sync_read(kPresentPosition, 4, ids, i % 2 == 1));
        ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
        ASSERT_EQ(r.replies.size(), 3u);
        if (r.attempts > 1) ++retried;
    }
    EXPECT_GT(retried, 3);
}

}  // namespace
}  // namespace arm
