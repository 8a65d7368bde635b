// The request guard: what arm-send refuses to send without --unsafe, for a Dynamixel arm whose
// servos' control tables it follows from the packets it sends and the READ replies it gets.
//
// A packet is refused when (besides the joint limits, request_checks.hpp)
// - a servo would refuse a write of it (dxl::check_write: read-only bytes, values out of range)
//   or cannot be shown to take it: a write of one byte of a 2-byte register whose other byte the
//   guard does not know (nothing wrote or read it) is refused, since the servo would combine it
//   with a byte of any value; a write that covers the whole register needs no other byte;
// - a register marked Safety::limited (control_table.cpp) would be left outside its limit:
//   goal_position outside the joint's limits (half a device unit of slack), cw/ccw_angle_limit
//   no longer covering every goal inside the joint's limits (which also forbids both at 0, wheel
//   mode), any of them outside its table range;
// - it writes a Safety::addressing register (id, baud_rate) or RESETs a servo of the model: the
//   servo would leave the model's bus, or another servo's id;
// - it would leave the two servos of a tandem pair (a joint with two devices, model.hpp) with
//   goal positions that disagree (as joint angles, by more than one device unit) or moving speeds
//   that differ: a WRITE, REG_WRITE + ACTION or SYNC_WRITE that moves one without the other, or
//   whose partner's goal the guard does not know, is refused;
// - an ACTION would fire a registered write the guard does not know (its REG_WRITE failed).
//
// What the guard assumes of the servos when arm-send starts: nothing of their tables, no write
// registered (REG_WRITE) and angle limits covering the joint limits (the factory 0..1023 does).
// DC models: the joint limits only (their packets carry whole positions, one controller a joint).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "arm/model/model.hpp"
#include "arm/protocol/control_table.hpp"

namespace arm::motion {

//! How a sent packet ended, as the bus master saw it.
enum class SendOutcome : uint8_t {
    confirmed,    //!< every servo it addresses answered without error bits
    unconfirmed,  //!< no status was due (broadcast, SYNC_WRITE, status return level < 2)
    failed,       //!< a status missing or with error bits: whether the servo took it is unknown
};

class RequestGuard {
public:
    explicit RequestGuard(const Model& model);

    //! "" when `packet` may be sent, else why not, naming the servo ids and registers.
    std::string check(std::span<const uint8_t> packet) const;
    //! Follows a packet that was sent (checked or sent with --unsafe).
    void sent(std::span<const uint8_t> packet, SendOutcome outcome);
    //! Follows a READ and its reply: the bytes the reply carries are the servo's.
    void read_reply(std::span<const uint8_t> request, std::span<const uint8_t> reply);
    //! What the guard knows of servo `id`'s table (nullptr for an id not in the model).
    const dxl::TableImage* image(int id) const;

    //! One write to one servo (WRITE, one SYNC_WRITE entry, a registered write).
    struct Write {
        int id = 0;
        uint8_t address = 0;
        std::vector<uint8_t> data;
    };

private:
    struct Servo {
        int joint = 0;  //!< 0..n-1, kGripperIndex = the gripper
        const Actuator* actuator = nullptr;
        const BusDevice* device = nullptr;
        double joint_min = 0, joint_max = 0;  //!< [rad] of its joint (or the gripper)
        dxl::TableImage image;
        std::optional<Write> registered;
        bool registered_unknown = false;
    };
    struct Effects;
    Effects effects(std::span<const uint8_t> packet) const;
    std::string check_write(const Servo& s, const Write& w, std::map<int, dxl::TableImage>& after) const;
    std::string check_tandem(const std::map<int, dxl::TableImage>& after, const std::vector<Write>& writes) const;
    const Servo* servo(int id) const;
    void forget(const Write& w);

    const Model& model_;
    std::map<int, Servo> servos_;
};

}  // namespace arm::motion
