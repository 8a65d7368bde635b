// Motion-command records (docs/cli.md "Records": what arm-grasp and arm-traj write and
// arm-packet-encode reads), the model-aware encoder that turns them into packets, and the inverse
// used by arm-send's safety checks: the joint targets a packet would set.
//
//   q1 .. qn | move q1 .. qn             all n joints of the model (RecordShape; 5 by default)
//   joint J DEG                          joint J (1..n) alone
//   gripper open|close|DEG               when the model has a gripper
//   ping ID|all | read ID REG [LEN] | write ID REG VALUE | reg-write ID REG VALUE | action |
//   reset ID | sync-write REG ID=VALUE ... | torque ID|all on|off
//   Protocol 2.0 (and bulk-read on 1.0):
//   sync-read REG ID ... | fast-sync-read REG ID ... | bulk-read ID:REG[:LEN] ... |
//   fast-bulk-read ID:REG[:LEN] ... | bulk-write ID:REG=VALUE ... | reboot ID |
//   factory-reset ID [all|except-id|except-id-and-baud] | clear ID | backup ID store|restore
//   trailing, any order: speed=DEG_PER_S  arm=right|left  t=MS
//
// REG is a register name of the servo's registry table (goal_position) or the address where one
// starts (116, 0x74). Parsing knows no protocol; the encoder refuses what its protocol lacks.
//
// Angles are degrees unless `rad`; speed= is deg/s (rad/s with `rad`). t= (arm-traj's timestamp
// for arm-send --rate) is carried in the command and ignored by the encoder.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "arm/model/model.hpp"
#include "arm/registry/servo_model.hpp"

namespace arm::motion {

using Bytes = std::vector<uint8_t>;

enum class Kind : uint8_t {
    move, joint, gripper,  // motion
    ping, read, write, reg_write, action, reset, sync_write, torque,  // raw protocol commands
    sync_read, fast_sync_read, bulk_read, fast_bulk_read, bulk_write,  // multi-servo (2.0)
    reboot, factory_reset, clear, backup,                              // servo upkeep (2.0)
};
std::string_view to_string(Kind k);  //!< the record keyword: "move", "reg-write", ...

enum class GripperTarget : uint8_t { open, close, angle };
enum class Side : uint8_t { unspecified, right, left };
//! factory-reset's option: what the servo keeps (e-manual, protocol2.md, Factory Reset).
enum class ResetScope : uint8_t { all, except_id, except_id_and_baud };
enum class BackupOp : uint8_t { store, restore };

//! One ID:REG[:LEN] (bulk-read) or ID:REG=VALUE (bulk-write) entry.
struct BulkEntry {
    int id = 0;
    std::string reg;  //!< as written
    int length = 0;   //!< bulk-read: LEN, 0 = the register's size
    long value = 0;   //!< bulk-write
    bool operator==(const BulkEntry&) const = default;
};

//! A move's joint angles [rad]: n of them (1..kMaxJoints; the thesis arms' 5 unless a record
//! of another shape set them), in fixed storage (no allocation per record). Iterates over the n.
struct JointAngles {
    std::array<double, kMaxJoints> v{};
    int n = kThesisJointCount;
    double& operator[](size_t i) { return v[i]; }
    double operator[](size_t i) const { return v[i]; }
    int size() const { return n; }
    double* begin() { return v.data(); }
    double* end() { return v.data() + n; }
    const double* begin() const { return v.data(); }
    const double* end() const { return v.data() + n; }
    bool operator==(const JointAngles& o) const { return n == o.n && std::equal(begin(), end(), o.begin()); }
};

//! What motion records the model reads: its joint count and whether it has a gripper. The
//! default is the thesis arms' (five joints and a gripper).
struct RecordShape {
    int joints = kThesisJointCount;
    bool gripper = true;
};
//! The shape of `model`'s motion records.
inline RecordShape record_shape(const Model& model) { return {joint_count(model), model.has_gripper}; }

struct Command {
    Kind kind = Kind::move;
    JointAngles q;                        //!< move: joint angles [rad]
    int joint = 0;                        //!< joint: 1..n
    double angle = 0;                     //!< joint / gripper (GripperTarget::angle) [rad]
    GripperTarget gripper = GripperTarget::angle;
    std::optional<double> speed;  //!< speed= [rad/s]
    Side arm = Side::unspecified;  //!< arm= (DC models: which arm receives it)
    std::optional<double> t_ms;    //!< t= [ms], carried, not encoded
    // Raw commands.
    int id = 0;          //!< device id; 254 = broadcast
    bool all = false;    //!< torque all
    std::string reg;     //!< REG as written (a control-table name or an address)
    int length = 0;      //!< read: LEN, 0 = the register's size
    long value = 0;      //!< write / reg-write
    std::vector<std::pair<int, long>> sync;  //!< sync-write ID=VALUE pairs in record order
    bool on = false;     //!< torque on
    std::vector<int> ids;          //!< sync-read / fast-sync-read ids in record order
    std::vector<BulkEntry> bulk;   //!< bulk-read / fast-bulk-read / bulk-write entries
    ResetScope scope = ResetScope::all;  //!< factory-reset
    BackupOp backup = BackupOp::store;   //!< backup
    bool operator==(const Command&) const = default;
};

//! Parses one record (comment already stripped) of a model of `shape` (a move of shape.joints
//! angles, joint 1..shape.joints, gripper only with one). Returns an error message naming the bad
//! token and what was expected, or nullopt.
std::optional<std::string> parse_command(std::string_view record, bool rad, Command& out,
                                         const RecordShape& shape = {});

//! The record text of a command (what arm-grasp writes); parse_command reads it back to an
//! equal command (angles printed with 17 significant digits).
std::string to_record(const Command& c, bool rad);

//! Protocol units used when a record has no speed= (DC: the SPEED field; SPEED 127 = the joint's
//! full speed, 0 = hold). 32 is one quarter of full speed: moderate for an arm that was not told
//! how fast to go. Dynamixel records without speed= leave moving_speed as it is.
inline constexpr uint8_t kDcDefaultSpeed = 32;

//! Appends the packets of one command for the model's protocol. On a bad command (outside joint
//! limits or a register's range, unknown register, read-only register, arm= on a Dynamixel
//! model, a command the protocol does not have) returns the message and leaves `out` as it was.
//! `packet_ends` (optional) receives the end offset in `out` of each packet appended.
//!
//! Dynamixel 1.0: move -> one SYNC_WRITE of goal_position (goal_position + moving_speed with
//! speed=) to every servo of joints 1..n in joint order; joint J -> a SYNC_WRITE to that joint's
//! servo(s); gripper -> a WRITE to the gripper servo; raw commands one packet each (torque ->
//! WRITE torque_enable, `all` = broadcast). Dynamixel 2.0 (each joint's registry servo): move ->
//! one SYNC_WRITE of goal_position (profile_velocity + goal_position with speed=), a BULK_WRITE
//! when the servos' registers differ, a WRITE for one servo; raw commands with the registers of
//! the servos they address. A move of another joint count, joint J outside 1..n or a gripper the
//! model lacks is refused. DC: move -> one arm packet WRITE of joints 1..n (n <= 6);
//! joint J and gripper -> a joint WRITE; ping / read -> a joint READ; write ID goal_position V ->
//! a joint WRITE (EN 1, default speed); torque ID|all on|off -> a joint WRITE with EN 1|0,
//! SPEED 0 (hold: no motion) and POS 360.
std::optional<std::string> encode(const Model& model, const Command& c, Bytes& out,
                                  std::vector<size_t>* packet_ends = nullptr);

//! Raw commands when there is no arm: for `protocol` (dynamixel1, dynamixel2 or dc), registers
//! named from `servo`'s registry table (required for Dynamixel, ignored for DC). Motion records
//! are refused (they need an arm's joints), as is a command the protocol does not have; values
//! are checked against the register's range and access. Otherwise as encode().
std::optional<std::string> encode_raw(Protocol protocol, const registry::ServoModel* servo,
                                      const Command& c, Bytes& out,
                                      std::vector<size_t>* packet_ends = nullptr);

//! What a packet would make the arm do, in joint terms. Unset = not touched by the packet.
struct Targets {
    std::array<std::optional<double>, kMaxJoints> q;      //!< goal angles [rad] of joints 0..n-1
    std::optional<double> gripper;                         //!< [rad]
    std::array<std::optional<double>, kMaxJoints> speed;  //!< [rad/s]
    std::optional<double> gripper_speed;                   //!< [rad/s]
    //! Motor enable (torque_enable / DC EN) per joint 0..n-1, the gripper at kGripperIndex.
    std::array<std::optional<bool>, kGripperIndex + 1> enable;
    std::vector<int> unknown_ids;  //!< device ids the packet writes that the model does not have
    //! DC: the arm the packet addresses (its ARM field or its controller ids), whose model
    //! (model_for_side) maps the targets back to raw positions; unspecified for Dynamixel.
    Side side = Side::unspecified;
    bool moves() const;            //!< any q or gripper target
};

struct TargetsResult {
    Targets targets;
    //! Non-empty when the packet is not a valid request of the model's protocol, or would drive
    //! a tandem pair to different joint angles (more than one raw unit apart).
    std::string error;
    bool ok() const { return error.empty(); }
};

//! The joint/gripper targets a request packet (one whole packet, as the framer gives it) would
//! set on `model`'s arm. Dynamixel: WRITE / REG_WRITE / SYNC_WRITE touching goal_position,
//! moving_speed (0 = full speed: the joint's max_speed) or torque_enable; broadcast WRITEs apply
//! to every servo of the model. DC: joint WRITEs and arm-packet WRITE entries (for a DC model
//! either arm is mapped through the built-in model of that side); SPEED 0 means hold, so no
//! position target is reported for it. Reads, pings and the rest set nothing.
TargetsResult targets_of_packet(const Model& model, std::span<const uint8_t> packet);

//! The model for the arm a DC command goes to: `model` itself when it is that arm (or the side
//! is unspecified), else the built-in dc-arm / dc-arm-left.
const Model& model_for_side(const Model& model, Side side);

}  // namespace arm::motion
