// Traffic of the other protocol (protocol_witness.hpp). Every packet here is written out by hand
// with its checksum worked: CKS = ~(sum of ID .. last parameter) & FF, docs/dc-protocol.md
// section 1, the same rule as Dynamixel 1.0's.
#include "arm/protocol/protocol_witness.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace arm;
using stream::ProtocolWitness;
using stream::Protocols;
using Bytes = std::vector<uint8_t>;

namespace {

// Dynamixel 1.0: WRITE goal_position (30) = 512 to id 1: 01+05+03+1E+00+02 = 29, ~29 = D6.
const Bytes kDxlWrite{0xFF, 0xFF, 0x01, 0x05, 0x03, 0x1E, 0x00, 0x02, 0xD6};
// SYNC_WRITE address 30, 2 bytes: id 2 = 0x266, id 3 = 0x19A; the sum is 2B3, ~B3 = 4C.
const Bytes kDxlSyncWrite{0xFF, 0xFF, 0xFE, 0x0A, 0x83, 0x1E, 0x02, 0x02, 0x66, 0x02, 0x03, 0x9A, 0x01, 0x4C};
// PING id 1 (01+02+01 = 04, ~04 = FB): the same bytes as a DC joint READ of controller 1.
const Bytes kDxlPing{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB};
// DC: the worked examples of docs/dc-protocol.md sections 3 and 5.
const Bytes kDcJointWrite{0xFF, 0xFF, 0x03, 0x06, 0x00, 0x01, 0x40, 0x1C, 0x02, 0x97};
const Bytes kDcArm{0x05, 0x01, 0x01, 0x03, 0x00, 0x01, 0x40, 0x1C, 0x02, 0x9B};

ProtocolWitness witness(Protocols chosen, text::Direction d, const std::vector<Bytes>& packets) {
    ProtocolWitness w(chosen);
    for (const Bytes& p : packets) w.feed(d, p);
    w.finish();
    return w;
}

}  // namespace

TEST(ProtocolWitness, DynamixelTrafficReadAsDc) {
    const auto w = witness(Protocols::dc, text::Direction::unknown, {kDxlWrite, kDxlSyncWrite, kDxlPing});
    EXPECT_EQ(w.frames(), 3u);
    EXPECT_EQ(w.foreign(), 2u);  // the PING is also a DC READ: it says nothing
    EXPECT_EQ(w.own(), 0u);
    EXPECT_TRUE(w.mismatch());
    EXPECT_EQ(w.warning("standard input", "model dc-arm"),
              "warning: 2 of 3 packets on standard input read as Dynamixel 1.0, not as the DC "
              "protocol (model dc-arm); decode them with --protocol dxl1");
}

TEST(ProtocolWitness, DcTrafficReadAsDynamixel) {
    // The joint WRITE reads as a Dynamixel status (error byte 00) that answers no request.
    const auto w = witness(Protocols::dynamixel, text::Direction::unknown, {kDcArm, kDcJointWrite});
    EXPECT_EQ(w.foreign(), 2u);
    EXPECT_TRUE(w.mismatch());
    EXPECT_EQ(w.warning("cap.bin", "model ai-arm"),
              "warning: 2 of 2 packets on cap.bin read as the DC protocol, not as Dynamixel 1.0 "
              "(model ai-arm); decode them with --protocol dc");
}

TEST(ProtocolWitness, AStatusSentToTheDeviceIsNotOne) {
    // Host to device, the DC joint WRITE can only be a request: a DC one.
    const auto w = witness(Protocols::dynamixel, text::Direction::to_device, {kDcJointWrite});
    EXPECT_EQ(w.foreign(), 1u);
    EXPECT_TRUE(w.mismatch());
}

TEST(ProtocolWitness, OwnTrafficIsNoMismatch) {
    EXPECT_FALSE(witness(Protocols::dynamixel, text::Direction::unknown, {kDxlWrite, kDxlSyncWrite, kDxlPing}).mismatch());
    EXPECT_FALSE(witness(Protocols::dc, text::Direction::unknown, {kDcArm, kDcJointWrite}).mismatch());
    EXPECT_EQ(witness(Protocols::dc, text::Direction::unknown, {kDcArm, kDcJointWrite}).warning("x", "y"), std::nullopt);
    // A PING and its reply read as both protocols: no evidence either way.
    const Bytes reply{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC};  // 01+02+00 = 03, ~03 = FC
    EXPECT_FALSE(witness(Protocols::dc, text::Direction::unknown, {kDxlPing, reply}).mismatch());
    EXPECT_FALSE(witness(Protocols::dynamixel, text::Direction::unknown, {kDxlPing, reply}).mismatch());
}

TEST(ProtocolWitness, AFewStrayFramesDoNotOutweighTheChosenProtocol) {
    // One DC arm packet among three Dynamixel-only packets: Dynamixel still explains more.
    const auto w = witness(Protocols::dynamixel, text::Direction::unknown, {kDxlWrite, kDxlSyncWrite, kDxlWrite, kDcArm});
    EXPECT_EQ(w.foreign(), 1u);
    EXPECT_EQ(w.own(), 3u);
    EXPECT_FALSE(w.mismatch());
}

// Protocol 2.0 (DynamixelSDK's bytes, tests/vectors/dxl2-sdk-instructions.txt): PING id 1 and
// READ id 1 present_position (132, 4), read by no 1.0 or DC rule (LEN 0 after FF FF FD).
const Bytes kDxl2Ping{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E};
const Bytes kDxl2Read{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15};

TEST(ProtocolWitness, Dynamixel2TrafficReadAs1AndTheOtherWayRound) {
    const auto w = witness(Protocols::dynamixel, text::Direction::unknown, {kDxl2Ping, kDxl2Read, kDxlWrite});
    EXPECT_TRUE(w.mismatch());
    EXPECT_EQ(w.warning("cap.bin", "--protocol dxl1"),
              "warning: 2 of 3 packets on cap.bin read as Dynamixel 2.0, not as Dynamixel 1.0 "
              "(--protocol dxl1); decode them with --protocol dxl2");
    const auto v = witness(Protocols::dynamixel2, text::Direction::to_device, {kDcJointWrite, kDcArm, kDxl2Ping});
    EXPECT_TRUE(v.mismatch());
    EXPECT_EQ(v.warning("x", "servo XM430-W350"),
              "warning: 2 of 3 packets on x read as the DC protocol, not as Dynamixel 2.0 "
              "(servo XM430-W350); decode them with --protocol dc");
    EXPECT_FALSE(witness(Protocols::dynamixel2, text::Direction::unknown, {kDxl2Ping, kDxl2Read, kDxlWrite}).mismatch());
}
