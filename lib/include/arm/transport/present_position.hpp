// Where Protocol 2.0 servos are: a READ of a registry model's present_position, raw and in
// degrees (the model's position unit), once the servos have stopped (their moving register), for
// arm-send --read-back.
#pragma once

#include <cstdint>
#include <span>
#include <utility>

#include "arm/registry/servo_model.hpp"
#include "arm/transport/bus_master.hpp"

namespace arm {

struct PositionReading {
    TransactionResult transaction;  //!< the READ (a bus failure's status and message)
    int64_t raw = 0;                //!< the register's value (signed: a multi-turn position)
    double deg = 0;                 //!< raw x the model's degrees per tick
    //! Why the transaction gave no reading, "" when it did: a reading is only what a status
    //! carried, so a READ unanswered (status return level 0), a status with an error or without
    //! the register's bytes is none.
    std::string failure;
    bool device_error = false;  //!< of them: the status had error bits
    bool ok() const { return transaction.status == TransactionStatus::ok && failure.empty(); }
};

//! Reads servo `id`'s present_position through `master`.
PositionReading read_present_position(BusMaster& master, int id, const registry::ServoModel& model);

//! Until no servo of `servos` (id and model) moves: their `moving` registers read every
//! `poll_ns` until all are 0, or `timeout_ns` passes (on the transport's clock).
struct StillResult {
    PositionReading read;  //!< a failed READ of a moving register (its failure, as above)
    int moving_id = -1;    //!< a timeout: the first servo still moving
    bool ok() const { return read.ok() && moving_id < 0; }
};
StillResult wait_until_still(BusMaster& master, std::span<const std::pair<int, const registry::ServoModel*>> servos,
                             Nanos timeout_ns, Nanos poll_ns);

}  // namespace arm
