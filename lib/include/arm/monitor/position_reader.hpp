// Reading the present position of a set of servos in as few transactions as the protocol allows
// (what arm-record samples with): Protocol 2.0 servos whose present_position is at one address
// and size take one FAST_SYNC_READ (or SYNC_READ), servos of different tables one FAST_BULK_READ
// (or BULK_READ), and Protocol 1.0 servos, which have no sync read, one READ each. Which read
// each servo gets is planned once, from the registry models; a sample is one call. One servo
// that does not answer a multi-servo read loses the others' values with its own (a fast read's
// combined reply is never finished, a sync read's later servos wait for its status): the sample
// then READs each servo left without a value, so that only the silent one is missing.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "arm/transport/bus_master.hpp"
#include "arm/transport/servo_setup.hpp"

namespace arm::monitor {

enum class ReadKind : uint8_t {
    fast_sync_read,  //!< 2.0: one combined reply (e-manual protocol2.md, Fast Sync Read)
    sync_read,       //!< 2.0: one status per servo, in request order
    fast_bulk_read,  //!< 2.0, tables that differ: one combined reply
    bulk_read,       //!< 2.0, tables that differ: one status per servo
    each,            //!< a READ per servo (Protocol 1.0)
};
std::string_view to_string(ReadKind k);

//! How 2.0 servos are read when a choice is given (arm-record --read).
enum class ReadPreference : uint8_t { fast, plain, each };

//! One transaction of a sample: its packet, the servos it reads (indices into the reader's
//! servo list) and its kind.
struct PlannedRead {
    ReadKind kind = ReadKind::each;
    int protocol = 2;
    std::vector<std::uint8_t> packet;
    std::vector<size_t> servos;
};

//! The reads that take every servo's present_position once: the 2.0 servos in one transaction
//! (a sync read when every 2.0 servo's present_position is at one address and size, else a bulk
//! read), the 1.0 servos a READ each. `preference` each: every servo a READ.
std::vector<PlannedRead> plan_position_reads(const std::vector<setup::Servo>& servos, ReadPreference preference);

struct PositionSample {
    //! Raw present_position per servo (the reader's order); nullopt where it did not answer.
    std::vector<std::optional<int64_t>> raw;
    int transactions = 0;
    int missing = 0;          //!< servos without a value
    bool port_failed = false;
    std::string problem;      //!< the first failure's message
};

class PositionReader {
public:
    PositionReader(Transport& transport, std::vector<setup::Servo> servos, const setup::LinkOptions& link,
                   ReadPreference preference = ReadPreference::fast);
    const std::vector<setup::Servo>& servos() const { return servos_; }
    const std::vector<PlannedRead>& plan() const { return plan_; }
    //! One sample: every planned read, in order.
    PositionSample read();

private:
    //! One transaction; the values it gave into `out`. false when the port failed.
    bool take(int protocol, const std::vector<std::uint8_t>& packet, const std::vector<size_t>& servos, PositionSample& out);
    void take_all(PositionSample& out);
    std::vector<setup::Servo> servos_;
    std::vector<PlannedRead> plan_;
    std::optional<BusMaster> master1_, master2_;
};

}  // namespace arm::monitor
