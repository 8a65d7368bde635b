// The DC-Robot Arm wire protocol, version 1 (docs/dc-protocol.md; thesis Tables 4.2-4.5), as pure
// codecs over bytes. Two packet kinds:
//
//   joint packet:  FF FF ID LEN INSTR P1..Pn CKS         CKS = ~(ID + .. + Pn) & 0xFF
//                  WRITE (00): EN SPEED POS_L POS_H; READ (01): no parameters
//   joint status:  FF FF ID LEN ERR [POS_L POS_H] CKS    LEN 2 (WRITE reply) or 4 (READ reply)
//   arm packet:    05 ARM N {JID INSTR EN SPEED POS_L POS_H} x N CKS   CKS = ~(ARM .. last) & 0xFF
//
// Positions 0..720 in 0.5° steps (360 = joint zero), speeds 0..127 (0 = hold).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "arm/protocol/checksum.hpp"
#include "arm/protocol/error_bits.hpp"
#include "arm/protocol/ff_frame.hpp"

namespace arm::dc {

using Bytes = std::vector<uint8_t>;

inline constexpr uint8_t kHeader = protocol::kFfHeader;  //!< each of the two header bytes
inline constexpr uint8_t kStartCode = 0x05;  //!< arm packet start (ASCII ENQ)
inline constexpr uint8_t kBroadcastId = 0xFE;
inline constexpr uint8_t kMinId = 1, kMaxId = 12;  //!< 1-6 right arm, 7-12 left arm
inline constexpr uint16_t kPositionMax = 720;      //!< 0.5° per unit
inline constexpr uint16_t kPositionZero = 360;
inline constexpr uint8_t kSpeedMax = 127;
inline constexpr int kMaxJoints = 6;  //!< N of an arm packet: 1..6
inline constexpr size_t kJointWriteSize = 10, kJointReadSize = 6;
inline constexpr size_t kStatusSize = 6, kStatusWithPositionSize = 8;
inline constexpr size_t kArmMinSize = 10, kArmMaxSize = 40;  //!< 4 + 6N
inline constexpr size_t kMaxPacketSize = kArmMaxSize;

enum class Instr : uint8_t { write = 0x00, read = 0x01 };
inline constexpr uint8_t kWriteLength = 6;  //!< LEN of a joint WRITE: INSTR EN SPEED POS_L POS_H
inline constexpr uint8_t kReadLength = 2;   //!< LEN of a joint READ: INSTR
inline constexpr uint8_t kStatusLength = 2, kStatusWithPositionLength = 4;  //!< ERR [POS_L POS_H]
inline constexpr size_t kArmEntrySize = 6;  //!< JID INSTR EN SPEED POS_L POS_H

//! Whether `id` is a joint controller's (1..12).
constexpr bool is_joint_id(unsigned id) { return id >= kMinId && id <= kMaxId; }
//! The field rules of a WRITE's EN SPEED POS, for joint packets and arm-packet entries alike.
constexpr bool write_fields_ok(uint8_t enable, uint8_t speed, uint16_t position) {
    return enable <= 1 && speed <= kSpeedMax && position <= kPositionMax;
}
std::string_view to_string(Instr i);  //!< "write", "read"

//! ERR bits of a joint status packet.
enum ErrorBit : uint8_t {
    kErrPosition = 0x01,        //!< position out of range
    kErrSpeed = 0x02,           //!< speed out of range
    kErrInstruction = 0x04,     //!< unknown instruction
    kErrChecksum = 0x08,        //!< checksum error in the request
    kErrLength = 0x10,          //!< length does not fit the instruction
    kErrMotorDisabled = 0x20,   //!< motor disabled (state bit)
    kErrFollowing = 0x40,       //!< following error: position error above its limit (state bit)
};
//! The names of the ERR bits, the one table the decoder, the printer and the tools read.
inline constexpr protocol::ErrorBitName kErrorBits[] = {
    {kErrPosition, "position_range"},   {kErrSpeed, "speed_range"},
    {kErrInstruction, "unknown_instruction"}, {kErrChecksum, "checksum"},
    {kErrLength, "length"},             {kErrMotorDisabled, "motor_disabled"},
    {kErrFollowing, "following_error"},
};
//! position_range, speed_range, unknown_instruction, checksum, length, motor_disabled,
//! following_error for bits 0..6; "" otherwise.
std::string_view error_bit_name(int bit);
std::string error_names(uint8_t err);  //!< joined by '|', "none" for 0

//! ~(sum) & 0xFF over ID .. last parameter (joint packets) or ARM .. last byte (arm packets).
constexpr uint8_t checksum(std::span<const uint8_t> covered) { return protocol::inverted_sum(covered); }

//! Arm a joint controller id belongs to: 1 (ids 1-6), 2 (7-12), 0 otherwise.
int arm_of_id(int id);

//! One joint's command: the fields of a joint WRITE and of an arm-packet entry.
struct JointCommand {
    uint8_t id = 0;  //!< JID 1..12 (or FE for a broadcast joint packet)
    Instr instr = Instr::write;
    uint8_t enable = 1;      //!< 0 = motor disabled, 1 = enabled
    uint8_t speed = 0;       //!< 0..127, 0 = hold
    uint16_t position = kPositionZero;  //!< 0..720
    bool operator==(const JointCommand&) const = default;
};

struct ArmPacket {
    uint8_t arm = 1;  //!< 1 right, 2 left
    uint8_t count = 0;
    std::array<JointCommand, kMaxJoints> joints{};
    std::span<const JointCommand> entries() const { return {joints.data(), count}; }
    bool operator==(const ArmPacket& o) const {
        return arm == o.arm && count == o.count &&
               std::equal(joints.begin(), joints.begin() + count, o.joints.begin());
    }
};

struct JointStatus {
    uint8_t id = 0;
    uint8_t error = 0;
    std::optional<uint16_t> position;  //!< present position (READ replies only)
    bool operator==(const JointStatus&) const = default;
};

// ---- building (std::invalid_argument on values the protocol cannot carry: a caller bug) ----

void append_joint_request(Bytes& out, const JointCommand& c);  //!< WRITE or READ by c.instr
Bytes joint_write(uint8_t id, uint8_t enable, uint8_t speed, uint16_t position);
Bytes joint_read(uint8_t id);
void append_status(Bytes& out, const JointStatus& s);
Bytes status(const JointStatus& s);
//! Checks ARM, N, JIDs (in the arm, no repeats) and field ranges; READ entries are sent with
//! EN SPEED POS = 0 whatever they hold.
void append_arm_packet(Bytes& out, const ArmPacket& p);
Bytes arm_packet(const ArmPacket& p);

// ---- parsing --------------------------------------------------------------------------

enum class Error : uint8_t {
    ok,
    need_more,        //!< a prefix of a possibly valid packet
    bad_start,        //!< not FF FF (joint) / 05 (arm)
    bad_id,           //!< ID not 1..12 (or FE for a request)
    bad_length,       //!< LEN does not fit the instruction / status
    bad_checksum,
    bad_instruction,  //!< INSTR not 00/01
    bad_enable,       //!< EN not 0/1
    position_range,   //!< POS above 720
    speed_range,      //!< SPEED above 127
    bad_error_byte,   //!< status ERR with bit 7 set
    bad_arm,          //!< ARM not 1-2
    bad_count,        //!< N not 1-6
    bad_jid,          //!< a JID outside the arm
    repeated_jid,
};
std::string_view to_string(Error e);

template <class T>
struct Decoded {
    Error error = Error::bad_start;
    T value{};
    size_t size = 0;               //!< bytes of the packet (when framing held)
    uint8_t expected_checksum = 0;  //!< for bad_checksum
    bool ok() const { return error == Error::ok; }
};

//! A joint WRITE or READ request at the start of `bytes` (never reads past it).
Decoded<JointCommand> decode_joint_request(std::span<const uint8_t> bytes);
//! A joint status packet at the start of `bytes`.
Decoded<JointStatus> decode_status(std::span<const uint8_t> bytes);
//! An arm packet at the start of `bytes`.
Decoded<ArmPacket> decode_arm_packet(std::span<const uint8_t> bytes);

//! The ERR bits a joint controller answers to a joint request whose framing holds (FF FF ID LEN
//! .. CKS spanning LEN) but that it must not execute; 0 when the request is valid. Bits: 08 bad
//! checksum (then nothing else is checked), 04 unknown instruction, 10 length, 01 position,
//! 02 speed. Its state bits (20, 40) are the caller's to add. An EN other than 0/1 has no error
//! bit (docs/dc-protocol.md; firmware: 01): not flagged here (decode_joint_request: bad_enable).
uint8_t request_error_bits(std::span<const uint8_t> packet);

//! Whether the controller(s) addressed by a valid joint request answer: never for broadcast.
inline bool expects_reply(const JointCommand& request) { return request.id != kBroadcastId; }
//! The size of the status a joint request (or an arm-packet entry) calls for, the one size a
//! reply may have to be taken for it: with the position for a READ, without for a WRITE.
constexpr size_t status_size(Instr instr) {
    return instr == Instr::read ? kStatusWithPositionSize : kStatusSize;
}
//! The size of the status every controller named in an arm packet answers, READ or WRITE: with
//! its position (docs/dc-protocol.md, arm packets).
inline constexpr size_t kArmStatusSize = kStatusWithPositionSize;

// ---- units ----------------------------------------------------------------------------

//! Joint angle [deg] of a protocol position with the default zero (360) and direction +1.
inline double position_to_deg(uint16_t pos) { return (pos - double(kPositionZero)) * 0.5; }

}  // namespace arm::dc
