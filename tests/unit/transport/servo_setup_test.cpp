// Setting up one servo (servo_setup.hpp) against a scripted Protocol 2.0 servo: what is sent, and
// what is refused before anything is. Register facts from data/servos/XM430-W350.toml (the
// e-manual's docs/en/dxl/x/xm430-w350.md): LED(65, RAM), Torque Enable(64), Operating Mode(11,
// EEPROM), Goal Position(116, 4 bytes, -1,048,575 to 1,048,575).
#include <gtest/gtest.h>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/transport/servo_setup.hpp"
#include "transport/scripted_transport.hpp"

namespace arm::setup {
namespace {

using Bytes = std::vector<std::uint8_t>;

const registry::ServoModel& xm430() { return *registry::find_servo("XM430-W350"); }

Servo xm(int id = 1) { return Servo{id, 2, 1'000'000, 1020, 45, &xm430()}; }

// A servo whose every READ answers `value` (one byte per register byte) and every other
// instruction an empty status.
void answer_reads_with(ScriptedTransport& fake, std::uint8_t value) {
    fake.responder = [value](std::span<const std::uint8_t> req, int) {
        const auto f = dxl2::parse_packet(req).frame;
        if (f.instruction == static_cast<std::uint8_t>(dxl2::Instruction::read))
            return dxl2::status(f.id, 0, Bytes(f.params[2], value));
        return dxl2::status(f.id, 0);
    };
}

TEST(ServoSetup, AWriteIsReadBack) {
    ScriptedTransport fake;
    answer_reads_with(fake, 1);
    Session s(fake, xm(), LinkOptions{0, 1, false});
    const registry::Register& led = *xm430().find("led");
    EXPECT_TRUE(s.write(led, 1, false).ok());
    ASSERT_EQ(fake.sent.size(), 2u) << "the WRITE, then the READ of it";
    EXPECT_EQ(fake.sent[0], dxl2::write(1, 65, Bytes{1}));
    EXPECT_EQ(fake.sent[1], dxl2::read(1, 65, 1));
    // A servo that keeps another value: the write did not take.
    answer_reads_with(fake, 0);
    const Outcome o = s.write(led, 1, false);
    EXPECT_EQ(o.status, Status::device_error);
    EXPECT_NE(o.message.find("reads back 0"), std::string::npos) << o.message;
}

TEST(ServoSetup, RefusalsSendNothingThatWrites) {
    ScriptedTransport fake;
    answer_reads_with(fake, 1);  // torque_enable reads 1: the torque is on
    Session s(fake, xm(), LinkOptions{0, 1, false});
    EXPECT_EQ(s.write(*xm430().find("goal_position"), 1'048'576, false).status, Status::refused);
    EXPECT_EQ(s.write(*xm430().find("present_position"), 0, false).status, Status::refused);
    EXPECT_EQ(s.write(*xm430().find("id"), 3, false).status, Status::refused) << "set-id does that";
    EXPECT_TRUE(fake.sent.empty());
    // EEPROM with the torque on: one READ of torque_enable, and no WRITE.
    const Outcome o = s.write(*xm430().find("operating_mode"), 1, false);
    EXPECT_EQ(o.status, Status::refused);
    EXPECT_NE(o.message.find("--torque-off"), std::string::npos) << o.message;
    ASSERT_EQ(fake.sent.size(), 1u);
    EXPECT_EQ(fake.sent[0], dxl2::read(1, 64, 1));
    // --torque-off: torque off first, then the write.
    fake.sent.clear();
    s.write(*xm430().find("operating_mode"), 1, true);
    ASSERT_GE(fake.sent.size(), 3u);
    EXPECT_EQ(fake.sent[1], dxl2::write(1, 64, Bytes{0}));
    EXPECT_EQ(fake.sent[2], dxl2::write(1, 11, Bytes{1}));
    // A rate the model lacks: nothing at all.
    fake.sent.clear();
    EXPECT_EQ(s.write_baud(12345, true).status, Status::refused);
    EXPECT_TRUE(fake.sent.empty());
}

// Where a factory reset leaves a servo, from the pages' initial values: the MX-28 (1.0, mx-28.md)
// ID 1 and Baud Rate 34, 2,000,000 / 35 = 57,142 bit/s, which serves 57,600 (0.794 %); the
// XM430-W350 ID 1 and Baud Rate 1 = 57,600 bit/s. Protocol 1.0's RESET resets everything.
TEST(ServoSetup, AResetServoIsWhereItsInitialIdAndRateSay) {
    using O = dxl2::FactoryResetOption;
    const Servo mx{4, 1, 1'000'000, 29, 24, registry::find_servo("MX-28")};
    const Servo mx_after = servo_after_reset(mx, static_cast<std::uint8_t>(O::all));
    EXPECT_EQ(mx_after.id, 1);
    EXPECT_EQ(mx_after.baud, 57'600);
    const Servo x = xm(3);
    const Servo all = servo_after_reset(Servo{3, 2, 115'200, 1020, 45, &xm430()}, static_cast<std::uint8_t>(O::all));
    EXPECT_EQ(all.id, 1);
    EXPECT_EQ(all.baud, 57'600);
    const Servo keep_id = servo_after_reset(Servo{3, 2, 115'200, 1020, 45, &xm430()}, static_cast<std::uint8_t>(O::except_id));
    EXPECT_EQ(keep_id.id, 3);
    EXPECT_EQ(keep_id.baud, 57'600);
    const Servo keep_both = servo_after_reset(x, static_cast<std::uint8_t>(O::except_id_and_baud));
    EXPECT_EQ(keep_both.id, 3);
    EXPECT_EQ(keep_both.baud, x.baud);
}

}  // namespace
}  // namespace arm::setup
