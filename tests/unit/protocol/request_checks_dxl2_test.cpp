// The Protocol 2.0 request checks (request_checks_dxl2.hpp) on packets built by the encoder,
// against the XM430-W350 and XL330-M288 control tables as the ROBOTIS e-manual gives them
// (docs/en/dxl/x/xm430-w350.md, docs/en/dxl/x/xl330-m288.md): the addresses below are read off
// those pages, not off the registry, so that a registry or a check that moves a register fails.
#include <gtest/gtest.h>

#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/request_checks_dxl2.hpp"
#include "arm/registry/registry.hpp"

namespace arm::dxl2check {
namespace {

using Bytes = std::vector<std::uint8_t>;

// XM430-W350: ID(7), Baud Rate(8), Operating Mode(11), Protocol Type(13), then Homing Offset(20):
// 14..19 hold no register; Max Position Limit(48, 4 bytes) default 4095, Min Position Limit(52)
// default 0, Velocity Limit(44) default 350; Torque Enable(64), LED(65, 0..1), Goal Current(102,
// 2 bytes, within +-Current Limit 1193), Goal Velocity(104, 4), Goal Position(116, 4), Present
// Position(132, 4, read-only).
constexpr std::uint16_t kId = 7, kBaud = 8, kMode = 11, kProtocol = 13, kGap = 14, kMaxLimit = 48;
constexpr std::uint16_t kTorque = 64, kLed = 65, kGoalCurrent = 102, kGoalVelocity = 104, kGoal = 116,
                        kPresent = 132;

const registry::ServoModel& xm430() { return *registry::find_servo("XM430-W350"); }
const registry::ServoModel& xl330() { return *registry::find_servo("XL330-M288"); }

ServoMap xm_only() { return ServoMap{&xm430(), {}}; }

Bytes v4(std::int32_t v) { return dxl2::value_bytes(static_cast<std::uint32_t>(v), 4); }
Bytes v2(std::int16_t v) { return dxl2::value_bytes(static_cast<std::uint16_t>(v), 2); }

TEST(RequestChecksDxl2, PassesWhatWritesNothing) {
    const ServoMap m = xm_only();
    const std::uint8_t ids[] = {1, 2};
    EXPECT_EQ(refusal(dxl2::ping(1), m), "");
    EXPECT_EQ(refusal(dxl2::ping(dxl2::kBroadcastId), m), "");
    EXPECT_EQ(refusal(dxl2::read(1, kPresent, 4), m), "");
    EXPECT_EQ(refusal(dxl2::sync_read(kPresent, 4, ids, true), m), "");
    EXPECT_EQ(refusal(dxl2::action(dxl2::kBroadcastId), m), "");
    EXPECT_EQ(refusal(dxl2::reboot(1), m), "");
}

TEST(RequestChecksDxl2, GoalPositionWithinThePositionLimitDefaults) {
    const ServoMap m = xm_only();
    EXPECT_EQ(refusal(dxl2::write(1, kGoal, v4(0)), m), "");
    EXPECT_EQ(refusal(dxl2::write(1, kGoal, v4(4095)), m), "");
    EXPECT_EQ(refusal(dxl2::write(1, kGoal, v4(4096)), m),
              "id 1: goal_position 4096 is outside 0..4095 (min_position_limit..max_position_limit, their XM430-W350 "
              "defaults)");
    EXPECT_NE(refusal(dxl2::write(1, kGoal, v4(-1)), m).find("goal_position -1 is outside 0..4095"), std::string::npos);
    // The same limit on a REG_WRITE (checked when registered: its ACTION carries nothing).
    EXPECT_NE(refusal(dxl2::reg_write(1, kGoal, v4(4096)), m), "");
    EXPECT_EQ(refusal(dxl2::reg_write(1, kGoal, v4(4095)), m), "");
}

TEST(RequestChecksDxl2, SymmetricLimitOfGoalVelocity) {
    // Goal Velocity within -Velocity Limit..Velocity Limit, 350 by default.
    const ServoMap m = xm_only();
    EXPECT_EQ(refusal(dxl2::write(1, kGoalVelocity, v4(350)), m), "");
    EXPECT_EQ(refusal(dxl2::write(1, kGoalVelocity, v4(-350)), m), "");
    EXPECT_NE(refusal(dxl2::write(1, kGoalVelocity, v4(351)), m).find("-350..350 (-velocity_limit..velocity_limit"),
              std::string::npos);
    EXPECT_NE(refusal(dxl2::write(1, kGoalVelocity, v4(-351)), m), "");
}

TEST(RequestChecksDxl2, RangeOfAPlainRegister) {
    const ServoMap m = xm_only();
    EXPECT_EQ(refusal(dxl2::write(1, kLed, Bytes{1}), m), "");
    EXPECT_EQ(refusal(dxl2::write(1, kLed, Bytes{2}), m), "id 1: led 2 is outside its range 0..1 (XM430-W350)");
}

TEST(RequestChecksDxl2, ReadOnlyPartialAndGaps) {
    const ServoMap m = xm_only();
    EXPECT_EQ(refusal(dxl2::write(1, kPresent, v4(0)), m), "id 1: present_position (address 132) is read-only");
    EXPECT_EQ(refusal(dxl2::write(1, kGoal, v2(0)), m), "id 1: a write of part of goal_position (address 116, 4 bytes)");
    EXPECT_EQ(refusal(dxl2::write(1, kGoal + 2, v2(0)), m), "id 1: a write of part of goal_position (address 116, 4 bytes)");
    EXPECT_EQ(refusal(dxl2::write(1, kGap, Bytes{0}), m), "id 1: address 14 is no register of the XM430-W350");
    // Two whole registers in one write: Torque Enable and LED.
    EXPECT_EQ(refusal(dxl2::write(1, kTorque, Bytes{1, 1}), m), "");
    // ... and the second one checked too.
    EXPECT_NE(refusal(dxl2::write(1, kTorque, Bytes{1, 2}), m).find("led 2"), std::string::npos);
}

TEST(RequestChecksDxl2, RegistersThatTakeTheServoOffTheBus) {
    const ServoMap m = xm_only();
    EXPECT_EQ(refusal(dxl2::write(1, kId, Bytes{2}), m), "id 1: a write of id takes the servo off this bus");
    EXPECT_EQ(refusal(dxl2::write(1, kBaud, Bytes{3}), m), "id 1: a write of baud_rate takes the servo off this bus");
    EXPECT_EQ(refusal(dxl2::write(1, kProtocol, Bytes{1}), m),
              "id 1: a write of protocol_type takes the servo off this bus");
    EXPECT_NE(refusal(dxl2::factory_reset(1, dxl2::FactoryResetOption::except_id_and_baud), m).find("FACTORY_RESET"),
              std::string::npos);
}

TEST(RequestChecksDxl2, EepromArea) {
    const ServoMap m = xm_only();
    EXPECT_EQ(refusal(dxl2::write(1, kMode, Bytes{3}), m),
              "id 1: operating_mode (address 11) is in the EEPROM area (set it up with arm-servo)");
    EXPECT_NE(refusal(dxl2::write(1, kMaxLimit, v4(100)), m).find("max_position_limit (address 48) is in the EEPROM"),
              std::string::npos);
}

TEST(RequestChecksDxl2, EveryEntryOfSyncAndBulkWrites) {
    const ServoMap m = xm_only();
    const Bytes ok = v4(100), over = v4(5000);
    const dxl2::SyncWriteEntry good[] = {{1, ok}, {2, ok}};
    const dxl2::SyncWriteEntry bad[] = {{1, ok}, {2, over}};
    EXPECT_EQ(refusal(dxl2::sync_write(kGoal, 4, good), m), "");
    EXPECT_NE(refusal(dxl2::sync_write(kGoal, 4, bad), m).find("id 2: goal_position 5000"), std::string::npos);
    const Bytes one{1};
    const dxl2::BulkWriteEntry bulk_ok[] = {{1, kLed, one}, {2, kGoal, ok}};
    const dxl2::BulkWriteEntry bulk_bad[] = {{1, kLed, one}, {2, kMaxLimit, ok}};
    EXPECT_EQ(refusal(dxl2::bulk_write(bulk_ok), m), "");
    EXPECT_NE(refusal(dxl2::bulk_write(bulk_bad), m).find("id 2: max_position_limit"), std::string::npos);
}

TEST(RequestChecksDxl2, MalformedWrites) {
    const ServoMap m = xm_only();
    // SYNC_WRITE of 4 bytes a servo whose entry holds 2: ADDR(2) LEN(2) ID DATA(LEN) does not add up.
    const Bytes params{kGoal, 0, 4, 0, 1, 0, 0};
    EXPECT_EQ(refusal(dxl2::packet(dxl2::kBroadcastId, dxl2::Instruction::sync_write, params), m),
              "sync_write: its entries are not ID and DATA of the length it gives");
    const Bytes address_only{kLed, 0};
    EXPECT_EQ(refusal(dxl2::packet(1, dxl2::Instruction::write, address_only), m), "write: no data after the address");
    EXPECT_EQ(refusal(dxl2::status(1, 0), m), "not a Protocol 2.0 instruction packet");
}

TEST(RequestChecksDxl2, ModelsById) {
    // The XL330-M288 takes a Goal Current up to its Current Limit 1750, the XM430-W350 up to 1193.
    const ServoMap m{nullptr, {{1, &xl330()}, {5, &xm430()}}};
    EXPECT_EQ(refusal(dxl2::write(1, kGoalCurrent, v2(1500)), m), "");
    EXPECT_NE(refusal(dxl2::write(5, kGoalCurrent, v2(1500)), m), "");
    EXPECT_EQ(refusal(dxl2::write(4, kLed, Bytes{1}), m), "id 4: no servo model for this id (--servo or --servos names it)");
    // A broadcast write is checked on every model: the XM430 at id 5 refuses it.
    EXPECT_EQ(refusal(dxl2::write(dxl2::kBroadcastId, kGoalCurrent, v2(1500)), m),
              "id 5: goal_current 1500 is outside its range -1193..1193 (XM430-W350)");
    EXPECT_EQ(refusal(dxl2::write(dxl2::kBroadcastId, kGoalCurrent, v2(1000)), m), "");
    EXPECT_NE(refusal(dxl2::write(dxl2::kBroadcastId, kLed, Bytes{1}), ServoMap{}).find("no servo model given"),
              std::string::npos);
}

TEST(RequestChecksDxl2, AddressedIds) {
    const ServoMap m{&xm430(), {{3, &xm430()}, {5, &xl330()}}};
    const auto ids_of = [&](const Bytes& p) {
        std::set<int> ids;
        collect_addressed_ids(p, m, ids);
        return ids;
    };
    const std::uint8_t two[] = {2, 4};
    EXPECT_EQ(ids_of(dxl2::sync_read(kPresent, 4, two)), (std::set<int>{2, 4}));
    const Bytes one{1};
    const dxl2::BulkWriteEntry bulk[] = {{7, kLed, one}, {9, kLed, one}};
    EXPECT_EQ(ids_of(dxl2::bulk_write(bulk)), (std::set<int>{7, 9}));
    EXPECT_EQ(ids_of(dxl2::write(6, kLed, one)), (std::set<int>{6}));
    EXPECT_EQ(ids_of(dxl2::write(dxl2::kBroadcastId, kLed, one)), (std::set<int>{3, 5}));
    EXPECT_EQ(ids_of(dxl2::status(1, 0)), std::set<int>{});
}

}  // namespace
}  // namespace arm::dxl2check
