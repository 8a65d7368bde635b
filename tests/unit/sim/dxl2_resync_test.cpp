// A Protocol 2.0 servo's receiver after a combined fast-read reply: a reply cut short (a servo
// that never sent its slot) must not swallow the host's next request, and a whole reply must be
// heard whole even when its data hold FF FF FD 00, which a combined reply, not byte-stuffed
// (e-manual, protocol2.md, Fast Sync Read), may carry.
#include <gtest/gtest.h>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"
#include "arm/transport/bus_master.hpp"

namespace arm {
namespace {

const registry::ServoModel& xm430() { return *registry::find_servo("XM430-W350"); }

BusMasterOptions master_options() {
    BusMasterOptions o;
    o.protocol = Protocol::dynamixel2;
    o.timing.baud = 1'000'000;
    o.timing.return_delay_us = 500;  // Return Delay Time 250 x 2 us, the XM430's initial value
    o.timing.latency_ms = 1;         // shorter than the servo's 5 ms receive gap: no help from it
    o.retries = 0;
    o.servo_model = &xm430();
    return o;
}

// goal_velocity (104, 4 bytes) = -1 is FF FF FF FF and profile_acceleration (108) = 253 is
// FD 00 00 00 (the XM430-W350 page's addresses): a FAST_SYNC_READ of 104..111 from both servos
// carries FF FF FD 00 inside each slot. Every servo must still take the reply as one packet and
// answer the PINGs after it at once.
TEST(Dxl2Resync, FastReplyHoldingAHeaderIsHeardWhole) {
    for (bool timed : {false, true}) {
        sim::BusOptions bo;
        bo.baud = 1'000'000;
        bo.timed = timed;
        auto bus = sim::make_servo_bus({sim::ServoGroup{&xm430(), {1, 2}, 0}}, bo);
        auto port = sim_transport(*bus, "sim");
        BusMaster m(*port, master_options());
        const std::uint8_t velocity[] = {0xFF, 0xFF, 0xFF, 0xFF}, acceleration[] = {0xFD, 0x00, 0x00, 0x00};
        for (std::uint8_t id : {1, 2}) {
            ASSERT_EQ(m.send(dxl2::write(id, 104, velocity)).status, TransactionStatus::ok);
            ASSERT_EQ(m.send(dxl2::write(id, 108, acceleration)).status, TransactionStatus::ok);
        }
        const std::uint8_t ids[] = {1, 2};
        for (int round = 0; round < 3; ++round) {
            const TransactionResult r = m.send(dxl2::sync_read(104, 8, ids, true));
            ASSERT_EQ(r.status, TransactionStatus::ok) << r.message;
            ASSERT_EQ(r.replies.size(), 2u);
            EXPECT_EQ(r.replies[1].data, (std::vector<std::uint8_t>{0xFF, 0xFF, 0xFF, 0xFF, 0xFD, 0x00, 0x00, 0x00}));
            for (std::uint8_t id : {1, 2}) EXPECT_EQ(m.send(dxl2::ping(id)).status, TransactionStatus::ok) << "id " << int(id);
        }
    }
}

// Id 3 dead: the combined reply of ids 1 2 3 stops after id 2's slot. The READ the host sends
// after its timeout (1 ms margin, under the servos' 5 ms receive gap) must be answered: the
// header after the pause starts a new packet. At 1 Mbit/s a 1-byte read: LEN 16 (a 23-byte
// reply), two slots give 18 bytes, so the next header arrives while 5 bytes are still "due".
TEST(Dxl2Resync, ReplyCutShortDoesNotSwallowTheNextRequest) {
    for (std::uint16_t length : {1, 4}) {
        sim::BusOptions bo;
        bo.baud = 1'000'000;
        bo.faults.dead = {3};
        auto bus = sim::make_servo_bus({sim::ServoGroup{&xm430(), {1, 2, 3}, 0}}, bo);
        auto port = sim_transport(*bus, "sim");
        BusMaster m(*port, master_options());
        const std::uint8_t ids[] = {1, 2, 3};
        EXPECT_EQ(m.send(dxl2::sync_read(132, length, ids, true)).status, TransactionStatus::no_reply);
        for (std::uint8_t id : {1, 2}) {
            const TransactionResult r = m.send(dxl2::read(id, 132, 4));
            EXPECT_EQ(r.status, TransactionStatus::ok) << "length " << length << ", id " << int(id) << ": " << r.message;
        }
    }
}

}  // namespace
}  // namespace arm
