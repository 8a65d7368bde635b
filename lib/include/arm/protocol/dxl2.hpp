// Dynamixel Protocol 2.0 (X-series, MX with the 2.0 firmware): pure codecs over bytes.
// Facts from the ROBOTIS e-manual, docs/en/dxl/protocol2.md (ROBOTIS-GIT/emanual).
//
//   instruction:  FF FF FD 00  ID  LEN_L LEN_H  INST      P1 .. Pn  CRC_L CRC_H
//   status:       FF FF FD 00  ID  LEN_L LEN_H  55   ERR  P1 .. Pn  CRC_L CRC_H
//
// LEN counts INST (and ERR), the parameters as sent and the two CRC bytes. The CRC is CRC-16
// with polynomial 0x8005, initial value 0, no reflection, over everything from the header to the
// last parameter. Inside INST .. Pn every FF FF FD is sent as FF FF FD FD (byte stuffing) so that
// no header appears inside a packet; LEN and the CRC count the stuffed bytes. The one exception is
// the combined reply to FAST_SYNC_READ and FAST_BULK_READ, which is never stuffed.
//
// The builders produce exactly the bytes ROBOTIS DynamixelSDK's Protocol2PacketHandler sends for
// the same call; tests/unit/protocol/dxl2_test.cpp holds them against bytes captured from the SDK
// (tests/vectors/dxl2-sdk-instructions.txt) and against the e-manual's worked examples.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace arm::dxl2 {

using Bytes = std::vector<uint8_t>;

inline constexpr std::array<uint8_t, 4> kHeader = {0xFF, 0xFF, 0xFD, 0x00};
inline constexpr uint8_t kBroadcastId = 0xFE;  //!< every servo executes; only reads and PING answer
inline constexpr uint8_t kMaxId = 0xFC;        //!< largest servo id: 252 (0xFD and 0xFF are not ids)
inline constexpr uint8_t kStuffing = 0xFD;     //!< the byte inserted after FF FF FD
//! Header (4), ID, LEN (2), INST, CRC (2): a packet without parameters.
inline constexpr size_t kMinPacketSize = 10;
inline constexpr uint16_t kMinLength = 3;
//! A PING's status packet [bytes]: header 4, id, LEN 2, INST, ERR, model number 2, firmware, CRC 2.
inline constexpr size_t kPingStatusSize = 14;  //!< LEN of a packet without parameters: INST + CRC
//! Largest whole packet this codec builds or accepts [bytes]: DynamixelSDK's TXPACKET_MAX_LEN
//! and RXPACKET_MAX_LEN for Protocol 2.0.
inline constexpr size_t kMaxPacketSize = 1024;

enum class Instruction : uint8_t {
    ping = 0x01,                  //!< no parameters; answered even at status return level 0
    read = 0x02,                  //!< ADDR(2) LEN(2)
    write = 0x03,                 //!< ADDR(2) DATA...
    reg_write = 0x04,             //!< ADDR(2) DATA..., held until ACTION
    action = 0x05,                //!< executes a registered REG_WRITE
    factory_reset = 0x06,         //!< OPTION: 0xFF all, 0x01 all but ID, 0x02 all but ID and baud
    reboot = 0x08,                //!< no parameters
    clear = 0x10,                 //!< 01 44 58 4C 22: multi-turn position back into one turn
    control_table_backup = 0x20,  //!< 01 (store) or 02 (restore), then 43 54 52 4C ("CTRL")
    status = 0x55,                //!< the instruction byte of every status packet
    sync_read = 0x82,             //!< broadcast: ADDR(2) LEN(2) ID...; one status per servo
    sync_write = 0x83,            //!< broadcast: ADDR(2) LEN(2) {ID DATA(LEN)}...
    fast_sync_read = 0x8A,        //!< as SYNC_READ; one combined status for all servos
    bulk_read = 0x92,             //!< broadcast: {ID ADDR(2) LEN(2)}...; one status per servo
    bulk_write = 0x93,            //!< broadcast: {ID ADDR(2) LEN(2) DATA(LEN)}...
    fast_bulk_read = 0x9A,        //!< as BULK_READ; one combined status for all servos
};

//! "ping", "read", ..., "fast_bulk_read": the names commands and printed packets use.
std::string_view to_string(Instruction i);
//! The instruction of a byte, or nullopt for a code Protocol 2.0 does not define.
std::optional<Instruction> instruction_from_byte(uint8_t code);

enum class FactoryResetOption : uint8_t { all = 0xFF, except_id = 0x01, except_id_and_baud = 0x02 };
enum class BackupOperation : uint8_t { store = 0x01, restore = 0x02 };
//! CLEAR's fixed parameters after option 01 (reset the multi-turn position).
inline constexpr std::array<uint8_t, 4> kClearMultiTurnKey = {0x44, 0x58, 0x4C, 0x22};
//! CONTROL_TABLE_BACKUP's fixed parameters after the operation: "CTRL".
inline constexpr std::array<uint8_t, 4> kBackupKey = {0x43, 0x54, 0x52, 0x4C};

// ---- the status error byte -----------------------------------------------------------------

//! Bit 7 of the error byte: the servo has a hardware error (read Hardware Error Status).
inline constexpr uint8_t kAlertBit = 0x80;
//! Bits 0-6 of the error byte: a number, not a set of bits.
enum class ErrorNumber : uint8_t {
    none = 0x00,
    result_fail = 0x01,   //!< the instruction could not be carried out
    instruction = 0x02,   //!< undefined instruction, or ACTION without REG_WRITE
    crc = 0x03,           //!< the instruction packet's CRC was wrong
    data_range = 0x04,    //!< a written value outside the register's range
    data_length = 0x05,   //!< a write shorter than the register
    data_limit = 0x06,    //!< a written value outside the configured limit
    access = 0x07,        //!< read-only or undefined address, or EEPROM written with torque on
};
//! The number's name ("data_range"), or "" for a number the e-manual does not define.
std::string_view error_number_name(uint8_t number);
//! The whole error byte as text: "none", "data_range", "alert", "alert|access",
//! "error_0x2a" for an undefined number.
std::string error_text(uint8_t error);
inline ErrorNumber error_number(uint8_t error) { return static_cast<ErrorNumber>(error & 0x7F); }
inline bool alert(uint8_t error) { return (error & kAlertBit) != 0; }

// ---- CRC and stuffing ----------------------------------------------------------------------

//! CRC-16/0x8005 (initial value `crc`, not reflected), continued over `bytes`.
uint16_t crc16(std::span<const uint8_t> bytes, uint16_t crc = 0);
//! Appends `body` with FD inserted after each FF FF FD.
void append_stuffed(Bytes& out, std::span<const uint8_t> body);
//! `body` with the FD after each FF FF FD removed (the inverse of append_stuffed).
Bytes unstuffed(std::span<const uint8_t> body);

// ---- building ------------------------------------------------------------------------------

//! Appends a whole instruction packet: header, id, LEN, `code`, the stuffed `params`, CRC.
//! Throws std::invalid_argument when the packet would exceed kMaxPacketSize or `id` is not a
//! servo id or the broadcast id (a caller bug, not an input error).
void append_packet(Bytes& out, uint8_t id, uint8_t code, std::span<const uint8_t> params);
Bytes packet(uint8_t id, Instruction instruction, std::span<const uint8_t> params = {});

Bytes ping(uint8_t id);
Bytes read(uint8_t id, uint16_t address, uint16_t length);
Bytes write(uint8_t id, uint16_t address, std::span<const uint8_t> data);
Bytes reg_write(uint8_t id, uint16_t address, std::span<const uint8_t> data);
Bytes action(uint8_t id);
Bytes factory_reset(uint8_t id, FactoryResetOption option);
Bytes reboot(uint8_t id);
Bytes clear_multi_turn(uint8_t id);
Bytes control_table_backup(uint8_t id, BackupOperation operation);
//! SYNC_READ (or FAST_SYNC_READ when `fast`) of `length` bytes at `address` from each id.
Bytes sync_read(uint16_t address, uint16_t length, std::span<const uint8_t> ids, bool fast = false);

struct SyncWriteEntry {
    uint8_t id = 0;
    Bytes data;  //!< exactly the length of the write
};
//! Throws std::invalid_argument when an entry's data is not `length` bytes long.
Bytes sync_write(uint16_t address, uint16_t length, std::span<const SyncWriteEntry> entries);

struct BulkReadEntry {
    uint8_t id = 0;
    uint16_t address = 0;
    uint16_t length = 0;
};
//! BULK_READ (or FAST_BULK_READ when `fast`).
Bytes bulk_read(std::span<const BulkReadEntry> entries, bool fast = false);

struct BulkWriteEntry {
    uint8_t id = 0;
    uint16_t address = 0;
    Bytes data;
};
Bytes bulk_write(std::span<const BulkWriteEntry> entries);

//! Little-endian bytes of a register value of `size` bytes (1, 2 or 4).
Bytes value_bytes(uint32_t value, int size);

// ---- parsing -------------------------------------------------------------------------------

enum class ParseStatus {
    ok,
    incomplete,  //!< the bytes end before the packet does (LEN says how many are needed)
    no_header,   //!< the bytes do not start with FF FF FD 00
    bad_length,  //!< LEN below 3, or the packet would exceed kMaxPacketSize
    bad_crc,     //!< the CRC does not match
};
std::string_view to_string(ParseStatus s);

//! One packet as it arrived: the instruction byte and the parameters with the stuffing removed
//! (for a status packet, params[0] is the error byte).
struct Frame {
    uint8_t id = 0;
    uint8_t instruction = 0;
    Bytes params;          //!< unstuffed (kept as sent for a combined fast-read reply)
    size_t size = 0;       //!< bytes the packet took on the wire, header to CRC
    uint16_t crc = 0;      //!< as received
    uint16_t expected_crc = 0;
    bool is_status() const { return instruction == static_cast<uint8_t>(Instruction::status); }
    //! A combined FAST_SYNC_READ / FAST_BULK_READ reply: a status from the broadcast id.
    bool is_fast_read_reply() const { return is_status() && id == kBroadcastId; }
};

struct ParseResult {
    ParseStatus status = ParseStatus::incomplete;
    Frame frame;          //!< filled when ok, and for bad_crc (with both CRCs)
    size_t needed = 0;    //!< for incomplete: the whole packet's size once LEN is known, else 0
};

//! Parses the packet at the start of `bytes` (trailing bytes are ignored).
ParseResult parse_packet(std::span<const uint8_t> bytes);

//! A packet's fields without copies, for a reader of packets the framer has checked (the
//! text decoder): `params` are parse_packet's frame's params, viewed in the packet when it holds
//! no stuffing, else unstuffed into the caller's scratch room.
struct PacketView {
    uint8_t id = 0;
    uint8_t instruction = 0;
    std::span<const uint8_t> params;
    bool is_status() const { return instruction == static_cast<uint8_t>(Instruction::status); }
    bool is_fast_read_reply() const { return is_status() && id == kBroadcastId; }
};
//! The packet at the start of `bytes`, its CRC not checked again: parse_packet's frame of it
//! when the bytes hold a whole packet, else an empty view (id 0, instruction 0, no params), as
//! parse_packet's frame is then. The view's params may point into `scratch`.
PacketView view_packet(std::span<const uint8_t> bytes, std::array<uint8_t, kMaxPacketSize>& scratch);

// ---- status replies ------------------------------------------------------------------------

//! A servo's answer: its id, error byte and data.
struct Reply {
    uint8_t id = 0;
    uint8_t error = 0;
    Bytes data;
};

//! The status in a status frame, or nullopt when the frame is not a status or has no error byte.
std::optional<Reply> status_reply(const Frame& frame);

//! The slots of a combined fast-read reply, given each servo's read length in request order
//! (all equal for FAST_SYNC_READ). nullopt when the frame's size does not fit those lengths:
//! N servos of lengths L1..LN take N * 4 - 2 + ΣLi parameter bytes (each slot: error, id, data,
//! and its running CRC, the last slot's CRC being the packet's own).
std::optional<std::vector<Reply>> fast_read_slots(const Frame& frame,
                                                  std::span<const uint16_t> lengths);

//! A servo's answer viewed in the packet that holds it.
struct ReplyView {
    uint8_t id = 0;
    uint8_t error = 0;
    std::span<const uint8_t> data;
};
//! fast_read_slots over a combined reply's parameters without copies: fills the first
//! lengths.size() of `slots` (which must have room) and returns true when the parameters fit
//! the lengths, else false.
bool fast_read_slot_views(std::span<const uint8_t> params, std::span<const uint16_t> lengths,
                          std::span<ReplyView> slots);

//! Builds a status packet (for the simulated servo and for tests): stuffed unless `stuff` is
//! false. A fast-read reply is built by fast_read_reply instead.
Bytes status(uint8_t id, uint8_t error, std::span<const uint8_t> data = {}, bool stuff = true);
//! The combined reply to a fast read, as the servos build it together: one header from the
//! broadcast id, then each reply's error, id, data and running CRC; never stuffed.
Bytes fast_read_reply(std::span<const Reply> replies);

//! A little-endian register value from `data` (1, 2 or 4 bytes), or nullopt for other sizes.
std::optional<uint32_t> value_of(std::span<const uint8_t> data);

}  // namespace arm::dxl2
