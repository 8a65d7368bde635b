// The bus master against a scripted in-memory transport (ninja-style fake) and the simulator.
#include <gtest/gtest.h>

#include "arm/connect/open_port.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"
#include "arm/transport/bus_master.hpp"
#include "transport/scripted_transport.hpp"

namespace arm {
namespace {

using Bytes = std::vector<std::uint8_t>;

BusMasterOptions options(int retries = 2) {
    BusMasterOptions o;
    o.timing.baud = 1000000;
    o.timing.return_delay_us = 500;
    o.timing.latency_ms = 1;
    o.retries = retries;
    return o;
}

// The ai-arm's simulated bus in this process and a master over it (1 ms latency margin).
struct SimulatedArm {
    static BusMasterOptions master_options(const Model& m) {
        BusMasterOptions o;
        o.timing = model_timing(m, 0, 1);
        return o;
    }
    Model model = *builtin_model("ai-arm");
    std::unique_ptr<Transport> port = open_sim(model, 0).transport;  // ai-arm: never fails
    BusMaster master{*port, master_options(model)};
};

TEST(Timing, TimeoutFromBaudBytesDelayAndLatency) {
    BusTiming t;
    t.baud = 1000000;
    t.return_delay_us = 500;
    t.latency_ms = 20;
    const ExpectedReply one[] = {{1, 8}};
    // 8 + 8 bytes × 10 µs, one 500 µs return delay, 20 ms margin.
    EXPECT_EQ(reply_timeout_ns(t, 8, one), 160'000 + 500'000 + 20'000'000);
    t.baud = 115200;
    t.return_delay_us = 0;
    t.latency_ms = 0;
    t.slot_us = 2000;
    const ExpectedReply three[] = {{1, 8}, {2, 8}, {3, 8}};
    // 22-byte arm packet + 3 replies of 8 bytes = 46 bytes × 86.8 µs, plus three 2 ms slots.
    EXPECT_NEAR(static_cast<double>(reply_timeout_ns(t, 22, three)), 46 * 10 * 1e9 / 115200 + 6e6, 2);
    EXPECT_EQ(wire_time_ns(1, 1000000), 10'000);
}

TEST(ExpectedReplies, FollowTheProtocolAndStatusReturnLevel) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t> req, int) {
        return dxl::status(req[2], 0);
    };
    BusMaster m(fake, options());
    EXPECT_EQ(m.expected_replies(dxl::ping(3)).size(), 1u);
    EXPECT_TRUE(m.expected_replies(dxl::ping(dxl::kBroadcastId)).empty());
    const auto rd = m.expected_replies(dxl::read(3, 36, 2));
    ASSERT_EQ(rd.size(), 1u);
    EXPECT_EQ(rd[0].id, 3);
    EXPECT_EQ(rd[0].size, 8u);
    const dxl::SyncWriteEntry e[] = {{1, {0, 2}}, {2, {0, 2}}};
    EXPECT_TRUE(m.expected_replies(dxl::sync_write(30, 2, e)).empty());
    // Status return level 1: READs answered, WRITEs not.
    const std::uint8_t one[] = {1};
    ASSERT_EQ(m.send(dxl::write(3, 16, one)).status, TransactionStatus::ok);
    EXPECT_EQ(m.status_return_level(3), 1);
    EXPECT_TRUE(m.expected_replies(dxl::write(3, 25, one)).empty());
    EXPECT_EQ(m.expected_replies(dxl::read(3, 36, 2)).size(), 1u);
    EXPECT_EQ(m.expected_replies(dxl::ping(3)).size(), 1u);
    EXPECT_EQ(m.expected_replies(dxl::write(4, 25, one)).size(), 1u) << "other servos keep level 2";

    BusMasterOptions dco = options();
    dco.protocol = Protocol::dc;
    BusMaster dcm(fake, dco);
    dc::ArmPacket p;
    p.arm = 1;
    p.count = 3;
    p.joints[0] = {4, dc::Instr::write, 1, 10, 400};
    p.joints[1] = {2, dc::Instr::read, 0, 0, 0};
    p.joints[2] = {6, dc::Instr::write, 1, 10, 300};
    const auto arm = dcm.expected_replies(dc::arm_packet(p));
    ASSERT_EQ(arm.size(), 3u);
    EXPECT_EQ(arm[0].id, 4);
    EXPECT_EQ(arm[1].id, 2);
    EXPECT_EQ(arm[2].id, 6);
    // docs/dc-protocol.md section 6: every entry, READ or WRITE, is answered with the 8-byte
    // status carrying the position.
    for (const ExpectedReply& e : arm) EXPECT_EQ(e.size, 8u);
    EXPECT_EQ(dcm.expected_replies(dc::joint_write(3, 1, 64, 540)).at(0).size, 6u);
    EXPECT_EQ(dcm.expected_replies(dc::joint_read(3)).at(0).size, 8u);
    EXPECT_TRUE(dcm.expected_replies(dc::joint_write(dc::kBroadcastId, 1, 64, 540)).empty());
}

// Protocol 1.0 BULK_READ (e-manual, docs/en/dxl/protocol1.md, Bulk Read): one status per listed
// servo in the order of the request, each id's first entry only, of 6 + L bytes; a servo at
// status return level 0 answers no read, nor then do the servos listed after it.
TEST(ExpectedReplies, ABulkReadWaitsForEachListedServoInOrder) {
    ScriptedTransport fake;
    BusMaster m(fake, options());
    const dxl::BulkReadEntry e[] = {{2, 7, 36}, {1, 3, 43}, {2, 7, 30}, {4, 5, 36}};
    const auto r = m.expected_replies(dxl::bulk_read(e));
    ASSERT_EQ(r.size(), 3u) << "id 7 listed twice answers once";
    EXPECT_EQ(r[0].id, 7);
    EXPECT_EQ(r[0].size, 8u);
    EXPECT_EQ(r[1].id, 3);
    EXPECT_EQ(r[1].size, 7u);
    EXPECT_EQ(r[2].id, 5);
    EXPECT_EQ(r[2].size, 10u);
    fake.responder = [](std::span<const std::uint8_t> req, int) { return dxl::status(req[2], 0); };
    const std::uint8_t zero[] = {0};
    ASSERT_EQ(m.send(dxl::write(3, 16, zero)).status, TransactionStatus::ok);
    const auto silenced = m.expected_replies(dxl::bulk_read(e));
    ASSERT_EQ(silenced.size(), 1u) << "id 3 at level 0: ids 3 and 5 do not answer";
    EXPECT_EQ(silenced[0].id, 7);
}

// The same through the simulated bus: an MX-28 id 1 and an MX-64 id 2 (resting at their
// position_center 2,048) read in one BULK_READ, ID 2's present position first, then ID 1's
// model number: 29 on the MX-28 page, 0x001D.
TEST(Transact, BulkReadOfTwoMxServosOnTheSimulatedBus) {
    std::string error;
    const auto groups = sim::parse_servo_list("MX-28:1,MX-64:2", error);
    ASSERT_EQ(groups.size(), 2u) << error;
    sim::BusOptions bo;
    bo.baud = 1'000'000;
    auto bus = sim::make_servo_bus(groups, bo);
    auto port = sim_transport(*bus, "sim");
    BusMaster m(*port, options(0));
    const dxl::BulkReadEntry e[] = {{2, 2, 36}, {2, 1, 0}};
    const TransactionResult r = m.send(dxl::bulk_read(e));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    ASSERT_EQ(r.replies.size(), 2u);
    EXPECT_EQ(r.replies[0].id, 2);
    EXPECT_EQ(r.replies[0].data, (Bytes{0x00, 0x08}));
    EXPECT_EQ(r.replies[1].id, 1);
    EXPECT_EQ(r.replies[1].data, (Bytes{0x1D, 0x00}));
}

TEST(Transact, CorruptReplyIsRetriedNeverAccepted) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t>, int attempt) {
        Bytes r = dxl::status(1, 0);
        if (attempt == 0) r[4] ^= 0x04;  // one bit flipped: checksum fails
        return r;
    };
    BusMaster m(fake, options());
    TransactionResult r = m.send(dxl::ping(1));
    EXPECT_EQ(r.status, TransactionStatus::ok);
    EXPECT_EQ(r.attempts, 2);
    EXPECT_EQ(r.corrupt, 1);
    ASSERT_EQ(r.replies.size(), 1u);
    EXPECT_EQ(r.replies[0].bytes, dxl::status(1, 0));

    fake.responder = [](std::span<const std::uint8_t>, int) {
        Bytes r = dxl::status(1, 0);
        r[5] ^= 0x80;
        return r;
    };
    r = m.send(dxl::ping(1));
    EXPECT_EQ(r.status, TransactionStatus::no_reply) << "only corrupt replies: never accepted";
    EXPECT_EQ(r.missing_id, 1);
    EXPECT_EQ(r.attempts, 3);
    EXPECT_NE(r.message.find("corrupt"), std::string::npos);
}

TEST(Transact, NoReplyNamesTheIdAndCountsAttempts) {
    ScriptedTransport fake;
    BusMaster m(fake, options(4));
    TransactionResult r = m.send(dxl::ping(9));
    EXPECT_EQ(r.status, TransactionStatus::no_reply);
    EXPECT_EQ(r.missing_id, 9);
    EXPECT_EQ(r.attempts, 5);
    EXPECT_EQ(fake.writes, 5);
    EXPECT_NE(r.message.find("id 9"), std::string::npos);
    EXPECT_NE(r.message.find("fake"), std::string::npos) << "names the port";
}

TEST(Transact, WrongIdIsNotAReply) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t>, int) { return dxl::status(2, 0); };
    BusMaster m(fake, options(0));
    const TransactionResult r = m.send(dxl::ping(1));
    EXPECT_EQ(r.status, TransactionStatus::no_reply);
    EXPECT_EQ(r.wrong_shape, 1) << "counted as corrupt, not ignored";
}

// A READ of present_position (2 bytes) calls for a status with exactly 2 parameters from id 1.
// Answers of 0, 1 and 4 parameters, intact and from id 1, are corrupt: counted, retried, never
// taken; the right shape on the last attempt is.
TEST(ReplyShape, AReadTakesOnlyAStatusWithTheBytesItAskedFor) {
    const std::vector<Bytes> wrong = {dxl::status(1, 0), dxl::status(1, 0, Bytes{0x00}),
                                      dxl::status(1, 0, Bytes{0x00, 0x02, 0x00, 0x00})};
    const Bytes right = dxl::status(1, 0, Bytes{0x34, 0x01});
    for (const Bytes& w : wrong) {
        ScriptedTransport fake;
        fake.responder = [&](std::span<const std::uint8_t>, int attempt) { return attempt < 2 ? w : right; };
        BusMaster m(fake, options(2));
        const TransactionResult r = m.send(dxl::read(1, 36, 2));
        ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
        EXPECT_EQ(r.attempts, 3);
        EXPECT_EQ(r.corrupt, 2);
        EXPECT_EQ(r.wrong_shape, 2);
        ASSERT_EQ(r.replies.size(), 1u);
        EXPECT_EQ(r.replies[0].bytes, right);

        BusMaster strict(fake, options(1));
        fake.writes = 0;
        const TransactionResult none = strict.send(dxl::read(1, 36, 2));
        EXPECT_EQ(none.status, TransactionStatus::no_reply) << "only wrong shapes: nothing accepted";
        EXPECT_TRUE(none.replies.empty());
        EXPECT_NE(none.message.find("2 corrupt replies rejected"), std::string::npos) << none.message;
    }
}

// A status saying the request arrived corrupt (the checksum bit) is no answer, even when its size
// fits (PING: 6 bytes): the request is sent again. For a READ it also has the wrong size.
TEST(ReplyShape, AChecksumErrorStatusIsRetried) {
    for (const Bytes& request : {dxl::ping(1), dxl::read(1, 36, 2)}) {
        ScriptedTransport fake;
        const bool read = request[4] == std::uint8_t(dxl::Instruction::read);
        const Bytes right = read ? dxl::status(1, 0, Bytes{0x00, 0x02}) : dxl::status(1, 0);
        fake.responder = [&](std::span<const std::uint8_t>, int attempt) {
            return attempt == 0 ? dxl::status(1, dxl::kErrChecksum) : right;
        };
        BusMaster m(fake, options(2));
        const TransactionResult r = m.send(request);
        ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
        EXPECT_EQ(r.attempts, 2);
        EXPECT_EQ(r.corrupt, 1);
        EXPECT_EQ(r.request_corrupt, 1);
        EXPECT_EQ(r.replies.at(0).bytes, right);
        EXPECT_EQ(r.replies.at(0).error, 0);
    }
}

// A reply of another id (a flipped id bit whose packet still checks) is counted as corrupt; the
// wait for the right one goes on within the same attempt.
TEST(ReplyShape, AnotherIdIsCountedAndTheRightReplyStillTaken) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t>, int) {
        Bytes r = dxl::status(3, 0, Bytes{0x00, 0x02});
        const Bytes right = dxl::status(2, 0, Bytes{0x00, 0x02});
        r.insert(r.end(), right.begin(), right.end());
        return r;
    };
    BusMaster m(fake, options(0));
    const TransactionResult r = m.send(dxl::read(2, 36, 2));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    EXPECT_EQ(r.attempts, 1);
    EXPECT_EQ(r.wrong_shape, 1);
    EXPECT_EQ(r.replies.at(0).id, 2);
}

// DC: a joint READ calls for the 8-byte status with the position; the 6-byte one is corrupt.
TEST(ReplyShape, ADcReadTakesOnlyTheStatusWithThePosition) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t>, int attempt) {
        dc::JointStatus st{3, 0, std::nullopt};
        if (attempt > 0) st.position = 400;
        return dc::status(st);
    };
    BusMasterOptions o = options(1);
    o.protocol = Protocol::dc;
    BusMaster m(fake, o);
    const TransactionResult r = m.send(dc::joint_read(3));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    EXPECT_EQ(r.wrong_shape, 1);
    EXPECT_EQ(r.replies.at(0).bytes.size(), dc::kStatusWithPositionSize);
}

// read_joint never makes a reading up: a servo told to answer nothing (status return level 0)
// leaves the READ without a reply, which is a failure, not joint angle -150 deg (raw 0).
TEST(Joints, NoStatusIsNoReading) {
    SimulatedArm arm;
    const Model& model = arm.model;
    BusMaster& m = arm.master;
    const std::uint8_t level0[] = {0};
    ASSERT_EQ(m.send(dxl::write(1, dxl::addr::status_return_level, level0)).status, TransactionStatus::ok);
    const JointReadResult j = read_joint(m, model, 0);
    EXPECT_FALSE(j.ok());
    EXPECT_EQ(j.transaction.missing_id, 1);
    EXPECT_NE(j.transaction.message.find("no reading from id 1"), std::string::npos) << j.transaction.message;
    EXPECT_TRUE(read_joint(m, model, 1).ok()) << "the other servos answer as before";
}

TEST(Transact, EchoIsSkipped) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t> req, int) {
        Bytes r(req.begin(), req.end());
        Bytes s = dxl::status(1, 0, std::vector<std::uint8_t>{0x00, 0x02});
        r.insert(r.end(), s.begin(), s.end());
        return r;
    };
    BusMasterOptions o = options(0);
    o.echo = true;
    BusMaster m(fake, o);
    TransactionResult r = m.send(dxl::read(1, 36, 2));
    ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
    EXPECT_EQ(r.echoes, 1);
    // Without --echo the master still does not mistake the echoed READ for its reply.
    BusMaster plain(fake, options(0));
    r = plain.send(dxl::read(1, 36, 2));
    ASSERT_EQ(r.status, TransactionStatus::ok);
    EXPECT_EQ(r.replies[0].bytes.size(), 8u);
    EXPECT_EQ(r.echoes, 1);
}

TEST(Transact, GoneIsReported) {
    ScriptedTransport fake;
    fake.gone = true;
    BusMaster m(fake, options());
    EXPECT_EQ(m.send(dxl::ping(1)).status, TransactionStatus::gone);
}

TEST(Transact, ErrorBitsAreCarried) {
    ScriptedTransport fake;
    fake.responder = [](std::span<const std::uint8_t>, int) { return dxl::status(1, dxl::kErrAngleLimit); };
    BusMaster m(fake, options());
    TransactionResult r = m.send(dxl::ping(1));
    ASSERT_EQ(r.status, TransactionStatus::ok);
    EXPECT_EQ(r.replies[0].error, dxl::kErrAngleLimit);
}

TEST(Transact, DroppedRepliesRetriedOnTheSimulatedBus) {
    const Model model = *builtin_model("ai-arm");
    SimPortOptions so;
    so.drop = 0.3;
    so.seed = 7;
    OpenResult port = open_sim(model, 0, so);
    ASSERT_TRUE(port.transport) << port.error;
    BusMasterOptions o;
    o.timing = model_timing(model, 0, 1);
    o.retries = 10;
    BusMaster m(*port.transport, o);
    int retried = 0;
    for (int i = 0; i < 40; ++i) {
        TransactionResult r = m.send(dxl::read(static_cast<std::uint8_t>(1 + i % 7), 36, 2));
        ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
        if (r.attempts > 1) ++retried;
    }
    EXPECT_GT(retried, 3);
}

TEST(Joints, ReadAndSettleOnTheSimulatedArm) {
    SimulatedArm arm;
    const Model& model = arm.model;
    BusMaster& m = arm.master;
    // Joint 4 (servo 5) to raw 700: (700 - 512) / (1023/300) = 55.13 deg.
    const std::uint8_t goal[] = {0xBC, 0x02};
    ASSERT_EQ(m.send(dxl::write(5, 30, goal)).status, TransactionStatus::ok);
    std::array<std::optional<double>, kThesisJointCount + 1> goals;
    goals[3] = deg_to_rad((700 - 512) * 300.0 / 1023.0);
    SettleResult s = wait_until_settled(m, model, goals, deg_to_rad(0.5), 5'000'000'000LL, 20'000'000);
    ASSERT_EQ(s.status, SettleResult::Status::settled);
    // Full speed 382 deg/s: 55° take 0.144 s (to within a poll).
    EXPECT_NEAR(static_cast<double>(s.elapsed_ns) * 1e-9, 55.13 / (60.0 / 0.157), 0.03);
    JointReadResult j = read_joint(m, model, 3);
    ASSERT_TRUE(j.ok());
    EXPECT_EQ(j.reading.raw, 700);
    EXPECT_FALSE(j.reading.moving);
    // An unreachable goal times out and says which joint.
    goals[3] = deg_to_rad(10);
    s = wait_until_settled(m, model, goals, deg_to_rad(0.5), 200'000'000, 20'000'000);
    EXPECT_EQ(s.status, SettleResult::Status::timeout);
    EXPECT_EQ(s.joint, 3);
}

}  // namespace
}  // namespace arm
