// Dynamixel Protocol 1.0 (RX-64, thesis Table 4.1): pure codecs over bytes.
//
//   instruction:  FF FF  ID  LEN  INSTR  P1 .. Pn  CKS     LEN = n + 2
//   status:       FF FF  ID  LEN  ERR    P1 .. Pn  CKS     CKS = ~(ID + LEN + INSTR|ERR + ΣP) & 0xFF
//
// The builders produce exactly the bytes ROBOTIS DynamixelSDK's Protocol1PacketHandler sends for
// the same call (ping, readTx, writeTxOnly, regWriteTxOnly, action, factoryReset,
// syncWriteTxOnly, bulkReadTx); tests/unit/dxl_test.cpp lists the vectors and the SDK calls.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "arm/protocol/checksum.hpp"
#include "arm/protocol/error_bits.hpp"
#include "arm/protocol/ff_frame.hpp"

namespace arm::dxl {

using Bytes = std::vector<uint8_t>;

inline constexpr uint8_t kHeader = protocol::kFfHeader;  //!< each of the two header bytes
inline constexpr uint8_t kBroadcastId = 0xFE;  //!< every servo executes, none replies
inline constexpr uint8_t kMaxId = 0xFD;        //!< largest servo id (RX-64: 0..253)
//! Largest whole packet, header to checksum: DynamixelSDK's TXPACKET_MAX_LEN / RXPACKET_MAX_LEN.
inline constexpr size_t kMaxPacketSize = 250;
inline constexpr size_t kMinPacketSize = 6;                    //!< FF FF ID LEN INSTR CKS
inline constexpr uint8_t kMinLength = 2;                       //!< LEN of a packet without parameters
inline constexpr uint8_t kMaxLength = kMaxPacketSize - 4;      //!< LEN byte limit: 246
inline constexpr size_t kMaxParams = kMaxLength - 2;           //!< 244 parameter bytes

enum class Instruction : uint8_t {
    ping = 0x01,        //!< no parameters; the servo answers with an empty status
    read = 0x02,        //!< ADDR LEN
    write = 0x03,       //!< ADDR DATA...
    reg_write = 0x04,   //!< ADDR DATA..., held until ACTION
    action = 0x05,      //!< executes registered REG_WRITEs; usually broadcast
    reset = 0x06,       //!< factory reset of the control table (SDK: factoryReset)
    sync_write = 0x83,  //!< broadcast: ADDR L {ID D1..DL} x k
    bulk_read = 0x92,   //!< broadcast: 00 {L ID ADDR} x k (MX series; the RX-64 does not support it)
};

//! "ping", "read", "write", "reg_write", "action", "reset", "sync_write", "bulk_read".
std::string_view to_string(Instruction i);
//! The instruction for a byte, or nullopt for an undefined code.
std::optional<Instruction> instruction_from_byte(uint8_t code);
//! False only for BULK_READ: an RX-64 answers it with the instruction error bit.
bool rx64_supports(Instruction i);

//! Status error bits (byte 4 of a status packet). Bit 7 is always 0.
enum ErrorBit : uint8_t {
    kErrInputVoltage = 0x01,  //!< supply outside the voltage limits (addresses 12, 13)
    kErrAngleLimit = 0x02,    //!< goal position outside the CW/CCW angle limits
    kErrOverheating = 0x04,   //!< internal temperature above the limit (address 11)
    kErrRange = 0x08,         //!< a value outside its range
    kErrChecksum = 0x10,      //!< the instruction packet's checksum was wrong
    kErrOverload = 0x20,      //!< the load cannot be held with the set torque
    kErrInstruction = 0x40,   //!< undefined instruction, or ACTION without REG_WRITE
};
//! The names of the error bits, the one table the decoder, the printer and the tools read.
inline constexpr protocol::ErrorBitName kErrorBits[] = {
    {kErrInputVoltage, "input_voltage"}, {kErrAngleLimit, "angle_limit"},
    {kErrOverheating, "overheating"},    {kErrRange, "range"},
    {kErrChecksum, "checksum"},          {kErrOverload, "overload"},
    {kErrInstruction, "instruction"},
};
//! Name of one error bit (0..6): input_voltage, angle_limit, overheating, range, checksum,
//! overload, instruction; "" for bit 7 and above.
std::string_view error_bit_name(int bit);
//! Names of the set bits joined by '|' ("angle_limit|overload"); "none" for 0.
std::string error_names(uint8_t error);

//! ~(sum of bytes) & 0xFF: the checksum over ID .. last parameter.
constexpr uint8_t checksum(std::span<const uint8_t> covered) { return protocol::inverted_sum(covered); }

// ---- building ---------------------------------------------------------------------------

//! Appends FF FF ID LEN CODE PARAMS CKS. Throws std::invalid_argument when params exceed
//! kMaxParams or id is 0xFF (a caller bug, not an input error).
void append_packet(Bytes& out, uint8_t id, uint8_t code, std::span<const uint8_t> params);
Bytes packet(uint8_t id, uint8_t code, std::span<const uint8_t> params);

Bytes ping(uint8_t id);
Bytes read(uint8_t id, uint8_t address, uint8_t length);
Bytes write(uint8_t id, uint8_t address, std::span<const uint8_t> data);
Bytes reg_write(uint8_t id, uint8_t address, std::span<const uint8_t> data);
Bytes action(uint8_t id = kBroadcastId);
Bytes reset(uint8_t id);
//! A status packet (what a servo sends): for the simulator and tests.
Bytes status(uint8_t id, uint8_t error, std::span<const uint8_t> params = {});

//! Little-endian bytes of a register value of `size` (1 or 2) bytes.
std::array<uint8_t, 2> le_bytes(uint16_t value);

//! One servo's part of a SYNC_WRITE: its id and `data_length` bytes.
struct SyncWriteEntry {
    uint8_t id = 0;
    std::vector<uint8_t> data;
};
//! SYNC_WRITE to broadcast: ADDR L {ID D1..DL}... Every entry's data must be `data_length`
//! bytes long (std::invalid_argument otherwise, or when the packet would exceed 250 bytes).
Bytes sync_write(uint8_t address, uint8_t data_length, std::span<const SyncWriteEntry> entries);
//! Allocation-free form over the SDK's flat parameter layout {ID D1..DL}...
void append_sync_write(Bytes& out, uint8_t address, uint8_t data_length,
                       std::span<const uint8_t> id_and_data);

struct BulkReadEntry {
    uint8_t length = 0;
    uint8_t id = 0;
    uint8_t address = 0;
};
//! BULK_READ to broadcast: 00 {L ID ADDR}... (decoded for completeness; RX-64 rejects it).
Bytes bulk_read(std::span<const BulkReadEntry> entries);

// ---- parsing ----------------------------------------------------------------------------

//! A view of one FF FF-framed packet inside a caller's buffer.
struct PacketView {
    uint8_t id = 0;
    uint8_t length = 0;  //!< the LEN byte
    uint8_t code = 0;    //!< instruction (requests) or error byte (status)
    std::span<const uint8_t> params;
    uint8_t checksum = 0;  //!< as received
    std::span<const uint8_t> bytes;  //!< the whole packet
};

enum class ParseStatus : uint8_t {
    ok,
    need_more,        //!< a prefix of a possibly valid packet: give more bytes
    bad_header,       //!< does not start FF FF
    bad_id,           //!< ID 0xFF (no servo can have it)
    bad_length,       //!< LEN below 2 or above 246
    bad_checksum,
    bad_instruction,  //!< undefined instruction code
    bad_parameters,   //!< parameter count does not fit the instruction
    bad_error_byte,   //!< status with bit 7 set, or from the broadcast id
};
std::string_view to_string(ParseStatus s);

struct ParseResult {
    ParseStatus status = ParseStatus::bad_header;
    PacketView packet;             //!< filled when the framing (header, id, length) held
    uint8_t expected_checksum = 0;  //!< for bad_checksum messages
};

//! Framing and checksum only: FF FF, ID != FF, 2 <= LEN <= 246, the checksum. Never reads past
//! `bytes`; a short buffer gives need_more.
ParseResult parse_frame(std::span<const uint8_t> bytes);
//! parse_frame, then the instruction rules (known code, parameter count).
ParseResult parse_instruction(std::span<const uint8_t> bytes);
//! parse_frame, then the status rules (ERR bit 7 clear, ID not broadcast).
ParseResult parse_status(std::span<const uint8_t> bytes);

//! Whether an instruction's parameters fit it (the rules of check_instruction over the raw
//! fields; false for an undefined code). Inline: the framer asks it of every packet it sees.
[[gnu::always_inline]] constexpr bool instruction_fits(uint8_t id, uint8_t code,
                                                      std::span<const uint8_t> params) {
    const size_t n = params.size();
    switch (code) {
        case uint8_t(Instruction::ping):
        case uint8_t(Instruction::action):
        case uint8_t(Instruction::reset): return n == 0;
        // READ of 0 bytes is meaningless; the RX-64 table is 50 bytes long.
        case uint8_t(Instruction::read): return n == 2 && params[1] > 0;
        case uint8_t(Instruction::write):
        case uint8_t(Instruction::reg_write): return n >= 2;
        case uint8_t(Instruction::sync_write): {  // ADDR L {ID D1..DL} x k, k >= 1
            if (id != kBroadcastId || n < 2) return false;
            const size_t l = params[1], rest = n - 2;
            return l != 0 && rest != 0 && rest % (l + 1) == 0;
        }
        case uint8_t(Instruction::bulk_read):  // 00 {L ID ADDR} x k, k >= 1
            return id == kBroadcastId && n >= 4 && params[0] == 0x00 && (n - 1) % 3 == 0;
        default: return false;
    }
}
//! Whether a status packet's id and error byte hold: bit 7 clear, not from the broadcast id.
constexpr bool status_fits(uint8_t id, uint8_t error) {
    return !(error & protocol::kErrorByteReserved) && id != kBroadcastId;
}

//! The instruction rules alone on a framed packet: ok, bad_instruction or bad_parameters.
ParseStatus check_instruction(const PacketView& p);
//! The status rules alone: ok or bad_error_byte.
ParseStatus check_status(const PacketView& p);

//! Parameters of a SYNC_WRITE, entry by entry (valid only for a packet that passed
//! check_instruction).
struct SyncWriteView {
    uint8_t address = 0;
    uint8_t data_length = 0;
    size_t count = 0;
    std::span<const uint8_t> entries;  //!< count × (1 + data_length) bytes
    uint8_t id(size_t i) const { return entries[i * (1u + data_length)]; }
    std::span<const uint8_t> data(size_t i) const {
        return entries.subspan(i * (1u + data_length) + 1, data_length);
    }
};
SyncWriteView sync_write_view(const PacketView& p);

//! Parameters of a BULK_READ (after the leading 00).
struct BulkReadView {
    size_t count = 0;
    std::span<const uint8_t> entries;  //!< count × 3 bytes: L ID ADDR
    BulkReadEntry entry(size_t i) const {
        return {entries[i * 3], entries[i * 3 + 1], entries[i * 3 + 2]};
    }
};
BulkReadView bulk_read_view(const PacketView& p);

//! Whether the sender waits for a status packet after this instruction, as DynamixelSDK's
//! txRxPacket does: never for the broadcast id or ACTION; BULK_READ is answered by each listed
//! servo in turn (see bulk_read_view), everything else by the addressed servo (status return
//! level 2, the RX-64 default).
bool expects_reply(const PacketView& instruction);

//! The status packet a unicast instruction calls for, the one shape a reply may have to be taken
//! for it (anything else is corrupt): from the addressed id, with as many parameters as a READ
//! asks for and none for every other instruction, sent only while the servo's status return level
//! is at least `min_return_level` (e-manual, Status Return Level: 0 answers PING only, 1 also
//! READ, 2 every instruction).
struct StatusShape {
    uint8_t id = 0;
    size_t params = 0;
    int min_return_level = 2;
    size_t size() const { return kMinPacketSize + params; }  //!< the whole packet [bytes]
};
//! nullopt when no status comes whatever the level: broadcast, SYNC_WRITE, BULK_READ (answered
//! servo by servo, which the RX-64 does not support). For a packet that passed check_instruction.
std::optional<StatusShape> status_shape(const PacketView& instruction);

}  // namespace arm::dxl
