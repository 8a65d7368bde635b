// The bus master: half-duplex request/reply transactions over a Transport (transport.hpp).
// Flushes stale input, writes a packet, collects the replies the packet calls for (none for
// broadcast and SYNC_WRITE, none when the status return level says so, one per named joint of a
// DC arm packet, in order; Protocol 2.0: one per servo of a SYNC or BULK READ in request order,
// the one combined reply of a FAST read, every servo that answers a broadcast PING), and retries
// on a timeout or a corrupt reply. A reply is taken only
// when its checksum holds and its id and size are those the request calls for (dxl::status_shape,
// dc::status_size) and it does not say the request arrived corrupt (the checksum error bit);
// anything else is corrupt: counted, never data. The timeout comes from the baud rate, the bytes on the wire, the devices' return delay
// and a latency margin (USB serial adapters hold received bytes up to their latency timer,
// 16 ms by default on FTDI chips).
#pragma once

#include <cstdint>
#include <array>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "arm/model/model.hpp"
#include "arm/registry/servo_model.hpp"
#include "arm/transport/port.hpp"

namespace arm {

//! One servo's part of a Protocol 2.0 FAST_SYNC_READ / FAST_BULK_READ combined reply.
struct FastSlot {
    int id = 0;
    std::uint16_t length = 0;  //!< data bytes read from it
};

//! A reply the master waits for.
struct ExpectedReply {
    int id = 0;         //!< device id the reply must carry (2.0 fast reads: the broadcast id)
    //! The packet size it must have [bytes] (also sets the timeout); Protocol 2.0: before byte
    //! stuffing, which can only lengthen a status on the wire (FF FF FD in its data gains an FD).
    size_t size = 0;
    size_t stuffing_margin = 0;  //!< 2.0: the most bytes stuffing can add (for the timeout) [bytes]
    //! 2.0 broadcast PING: a status of `size` from every servo that answers, each id once,
    //! collected until the line is quiet (BusMaster::broadcast_quiet_ns).
    bool every_id = false;
    //! 2.0 fast reads: the slots of the combined reply, in request order (empty otherwise).
    std::vector<FastSlot> slots = {};
};

//! What timing the line has.
struct BusTiming {
    int baud = 1000000;          //!< [bit/s], 8N1
    double return_delay_us = 0;  //!< devices' delay before replying [µs]
    double latency_ms = 20;      //!< margin for OS and adapter latency [ms]
    //! DC arm packets: each controller's reply slot [µs] (docs/dc-protocol.md: 2 ms at 115200
    //! baud, scaled with the baud rate); 0 for Dynamixel.
    double slot_us = 0;
};

//! Wire time of `bytes` bytes at `baud` (8N1: 10 bits a byte) [ns].
Nanos wire_time_ns(size_t bytes, int baud);

//! The reply timeout of a transaction [ns]: request and replies on the wire, one return delay
//! (and, with slots, one slot) per reply, plus the latency margin.
Nanos reply_timeout_ns(const BusTiming& timing, size_t request_bytes,
                       std::span<const ExpectedReply> replies);

enum class TransactionStatus {
    ok,        //!< every expected reply arrived intact
    no_reply,  //!< a reply was missing (or only corrupt) after every retry
    gone,      //!< the port vanished (EIO): a USB adapter unplugged, the pty's other end closed
    io_error,  //!< another write/read failure
};

//! One accepted reply. A 2.0 fast read gives one per servo, in request order, each with the
//! combined packet as `bytes` and its own slot's id, error and data.
struct Reply {
    int id = 0;
    std::uint8_t error = 0;             //!< the status packet's error byte
    std::vector<std::uint8_t> bytes;    //!< the whole packet
    std::vector<std::uint8_t> data;     //!< Dynamixel: the status's data after the error byte (2.0: unstuffed)
};

struct TransactionResult {
    TransactionStatus status = TransactionStatus::ok;
    std::vector<Reply> replies;   //!< accepted replies, in request order
    int missing_id = -1;          //!< no_reply: the first id that never answered intact
    int attempts = 0;             //!< writes made (1 + retries used)
    int corrupt = 0;              //!< replies rejected: bad checksum, or any of the two below
    int wrong_shape = 0;          //!< of them: intact, of an id or a size the request did not call for
    int request_corrupt = 0;      //!< of them: statuses saying the request arrived corrupt
    int echoes = 0;               //!< echoes of the request skipped
    Nanos round_trip_ns = 0;      //!< last attempt: write to the last reply byte (or write end)
    std::string message;          //!< failures: what happened, naming the port
};

//! What every transaction of a master has met, summed (a tool's end-of-run summary).
struct BusTotals {
    long transactions = 0, attempts = 0;
    long corrupt = 0, wrong_shape = 0, request_corrupt = 0;  //!< as in TransactionResult
    long failed = 0;  //!< transactions that ended without every reply (no_reply, gone, io_error)
};

struct BusMasterOptions {
    BusTiming timing;
    int retries = 2;     //!< extra attempts after a timeout or a corrupt reply
    bool echo = false;   //!< the adapter echoes every byte sent: read and check it first
    Protocol protocol = Protocol::dynamixel1;
    //! Protocol 2.0: the registry model of a servo the master has neither been told of
    //! (set_servo_model) nor heard answer a PING; nullptr = unknown, whose status return level
    //! stays at 2 (every 2.0 model's initial value) whatever is written.
    const registry::ServoModel* servo_model = nullptr;
};

//! Request/reply master over one transport. Remembers each Dynamixel servo's status return
//! level from the WRITEs it sends (1.0: address 16; 2.0: the status_return_level register of the
//! servo's registry model, REG_WRITE once ACTION comes, back to its initial value after REBOOT
//! and FACTORY_RESET), so that it waits only for replies that come: 2.0 level 0 answers PING
//! only, 1 also the reads, 2 everything.
class BusMaster {
public:
    BusMaster(Transport& transport, BusMasterOptions options);

    //! The replies a packet calls for, in order (empty for broadcast, SYNC_WRITE, ...). A packet
    //! that does not decode calls for none.
    std::vector<ExpectedReply> expected_replies(std::span<const std::uint8_t> packet) const;

    //! One transaction: flush, write, collect `expected`, retry.
    TransactionResult transact(std::span<const std::uint8_t> request,
                               std::span<const ExpectedReply> expected);
    //! transact(packet, expected_replies(packet)), then notes status-return-level changes.
    TransactionResult send(std::span<const std::uint8_t> packet);

    Transport& transport() { return transport_; }
    const BusMasterOptions& options() const { return options_; }
    //! Status return level the master assumes for a servo (2 unless a WRITE changed it).
    int status_return_level(int id) const;
    //! Tells the master servo `id`'s status return level (read from the servo, or inferred from
    //! what it answers), so that it waits only for the replies that level sends.
    void set_status_return_level(int id, int level) { status_return_level_[id] = level; }
    //! Protocol 2.0: the servo `id` is of `model` (a PING's model number says so too).
    void set_servo_model(int id, const registry::ServoModel& model);
    //! The model the master takes servo `id` for: told, learnt from a PING, else
    //! options().servo_model.
    const registry::ServoModel* servo_model(int id) const;
    //! Protocol 2.0 broadcast PING: how long the replies may take [ns]: every servo answers in
    //! the slot of its id, so the last slot (id 252) after the longest Return Delay Time of the
    //! registry's models (254 x 2 us), and the latency margin.
    Nanos broadcast_quiet_ns() const;
    //! Every transaction so far, summed.
    const BusTotals& totals() const { return totals_; }

private:
    void note_sent(std::span<const std::uint8_t> packet);
    // Protocol 2.0 (bus_master_dxl2.cpp).
    std::vector<ExpectedReply> expected_replies_dxl2(std::span<const std::uint8_t> packet) const;
    void note_sent_dxl2(std::span<const std::uint8_t> packet, const TransactionResult& result);
    void note_write_dxl2(int id, unsigned address, std::span<const std::uint8_t> data);
    void note_restart_dxl2(int id, bool factory_reset);
    TransactionResult run(std::span<const std::uint8_t> request, std::span<const ExpectedReply> expected);
    Transport& transport_;
    BusMasterOptions options_;
    std::map<int, int> status_return_level_;
    std::map<int, const registry::ServoModel*> servo_models_;  //!< 2.0: told or learnt
    std::map<int, std::vector<std::uint8_t>> registered_;      //!< 2.0: REG_WRITE packets awaiting ACTION
    BusTotals totals_;
};

// ---- joints over the bus ------------------------------------------------------------------

//! One joint's state as read from its (first) device.
struct JointReading {
    double angle = 0;     //!< [rad], through the model's actuator mapping
    int raw = 0;          //!< device units
    bool moving = false;  //!< RX-64 Moving register; DC: position changed since the last read
    std::uint8_t error = 0;  //!< the status packet's error byte
};

//! Reads joint `index` (0..n-1; n or more, kGripperIndex: the gripper): Dynamixel READ of present_position..moving (36..46),
//! DC joint READ. On failure returns the transaction with its status and message; a reading is
//! only ever what a reply carried (a reply without the position read is a failure, no_reply).
struct JointReadResult {
    TransactionResult transaction;
    JointReading reading;
    bool ok() const { return transaction.status == TransactionStatus::ok; }
};
JointReadResult read_joint(BusMaster& master, const Model& model, int index);

//! Polls the joints until each one with a goal has stopped within `tolerance` [rad] of it, or
//! `timeout_ns` passes (on the transport's clock), reading every `poll_ns`.
struct SettleResult {
    enum class Status { settled, timeout, bus_error } status = Status::settled;
    TransactionResult transaction;  //!< bus_error: the failed read
    int joint = -1;                 //!< timeout: the first joint not settled (kGripperIndex = gripper)
    double angle = 0, goal = 0;     //!< timeout: where it was and where it should be [rad]
    Nanos elapsed_ns = 0;
};
//! The goals to settle at: joints 0..n-1, the gripper at kGripperIndex; unset = not polled.
using SettleGoals = std::array<std::optional<double>, kGripperIndex + 1>;
SettleResult wait_until_settled(BusMaster& master, const Model& model, const SettleGoals& goals, double tolerance,
                                Nanos timeout_ns, Nanos poll_ns);
//! The same for a five-joint arm's goals, the gripper at index 5.
SettleResult wait_until_settled(BusMaster& master, const Model& model,
                                const std::array<std::optional<double>, kThesisJointCount + 1>& goals,
                                double tolerance, Nanos timeout_ns, Nanos poll_ns);

//! Polls joints 0..n-1 until none moves (RX-64 Moving register 0; DC: the same position on two
//! polls), or `timeout_ns` passes: for reading where an arm ended up whose goals are unknown.
SettleResult wait_until_stopped(BusMaster& master, const Model& model, Nanos timeout_ns, Nanos poll_ns);

//! The bus timing a model implies: its baud (or `baud` > 0), its return delay, the DC slot.
BusTiming model_timing(const Model& model, int baud, double latency_ms);

}  // namespace arm
