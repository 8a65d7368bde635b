// fw_app.c (the main loop on the chip) against the fake HAL: bytes in, reply bytes out while the
// port takes them, every elapsed tick drives the PWM and bridge pins.
#include <gtest/gtest.h>

#include <vector>

#include "fake_hal.hpp"
#include "fw_app.h"
#include "fw_test_util.hpp"

namespace {

TEST(FwApp, InitLeavesTheBridgeStoppedAndAnswersARead) {
    g_hal = FakeHal{};
    g_hal.id = 3;
    g_hal.cw = 777;
    g_hal.ccw = 65530;
    fw_joint j;
    ASSERT_EQ(fw_app_init(&j), 1);
    EXPECT_EQ(g_hal.inits, 1);
    EXPECT_EQ(g_hal.duty, 0);
    EXPECT_EQ(g_hal.bridge, FW_BRIDGE_STOP);
    for (uint8_t b : {0xFF, 0xFF, 0x03, 0x02, 0x01, 0xF9}) g_hal.rx.push_back(b);
    for (int i = 0; i < 20; ++i) fw_app_poll(&j);
    EXPECT_EQ(g_hal.tx, fwtest::status_bytes(3, 0x20, 360));
    EXPECT_EQ(g_hal.kicks, 20) << "every pass kicks the watchdog";
}

TEST(FwApp, TransmitsOnlyWhenTheUartIsReady) {
    g_hal = FakeHal{};
    g_hal.id = 3;
    fw_joint j;
    ASSERT_EQ(fw_app_init(&j), 1);
    g_hal.tx_ready = 0;
    for (uint8_t b : {0xFF, 0xFF, 0x03, 0x02, 0x01, 0xF9}) g_hal.rx.push_back(b);
    for (int i = 0; i < 5; ++i) fw_app_poll(&j);
    EXPECT_TRUE(g_hal.tx.empty());
    g_hal.tx_ready = 1;
    fw_app_poll(&j);
    EXPECT_EQ(g_hal.tx, fwtest::status_bytes(3, 0x20, 360)) << "every pending byte while the port has room";
}

TEST(FwApp, AWriteDrivesTheBridgeOnTheNextTick) {
    g_hal = FakeHal{};
    g_hal.id = 3;
    fw_joint j;
    ASSERT_EQ(fw_app_init(&j), 1);
    // The worked example: joint 3, enabled, speed 64, position 540.
    for (uint8_t b : {0xFF, 0xFF, 0x03, 0x06, 0x00, 0x01, 0x40, 0x1C, 0x02, 0x97}) g_hal.rx.push_back(b);
    for (int i = 0; i < 20; ++i) fw_app_poll(&j);
    EXPECT_EQ(g_hal.tx, fwtest::status_bytes(3, 0x00));
    for (int t = 0; t < 5; ++t) {
        g_hal.ticks = 1;
        EXPECT_EQ(fw_app_poll(&j), 1);
    }
    EXPECT_EQ(g_hal.bridge, FW_BRIDGE_CW);
    EXPECT_GT(g_hal.duty, 0);
    EXPECT_LE(g_hal.duty, 1023);
}

TEST(FwApp, ALateLoopRunsEveryTickItMissed) {
    g_hal = FakeHal{};
    g_hal.id = 3;
    fw_joint j;
    ASSERT_EQ(fw_app_init(&j), 1);
    g_hal.ticks = 7;
    EXPECT_EQ(fw_app_poll(&j), 7);
    EXPECT_EQ(j.now, 7);
    EXPECT_EQ(fw_app_poll(&j), 0);
    EXPECT_EQ(j.now, 7);
}

// 05 ARM N {JID INSTR EN SPEED POS_L POS_H} x N CKS (docs/dc-protocol.md), READ entries.
std::vector<uint8_t> arm_reads(uint8_t arm, const std::vector<uint8_t>& jids) {
    std::vector<uint8_t> b{0x05, arm, static_cast<uint8_t>(jids.size())};
    for (uint8_t jid : jids) b.insert(b.end(), {jid, 1, 0, 0, 0, 0});
    unsigned s = 0;
    for (size_t i = 1; i < b.size(); ++i) s += b[i];
    b.push_back(static_cast<uint8_t>(~s));
    return b;
}

// The port may drop other controllers' frames unqueued only while the core has no use for them:
// the main loop says 1 from the pass that hands it an arm packet (before that frame is done)
// until the packet's last slot is over, here timed out (2 ms a slot, nobody answers).
TEST(FwApp, ThePortHearsWhenOtherControllersFramesMatter) {
    g_hal = FakeHal{};
    g_hal.id = 3;
    fw_joint j;
    ASSERT_EQ(fw_app_init(&j), 1);
    fw_app_poll(&j);
    EXPECT_EQ(g_hal.listen, 0) << "no arm packet yet";
    for (uint8_t b : arm_reads(2, {7, 8})) g_hal.rx.push_back(b);
    fw_app_poll(&j);
    EXPECT_EQ(g_hal.frames_done, 1);
    EXPECT_EQ(g_hal.listen_at_done, 1) << "said before the arm packet is done (the port counts it done then)";
    EXPECT_EQ(g_hal.listen, 1) << "the arm-2 schedule runs: its replies end the slots";
    int ticks = 0;
    for (; ticks < 20 && g_hal.listen == 1; ++ticks) {
        g_hal.ticks = 1;
        fw_app_poll(&j);
    }
    EXPECT_EQ(g_hal.listen, 0) << "both slots over";
    EXPECT_GE(ticks, 2 * 2) << "not before two 2 ms slots";
    EXPECT_LE(ticks, 2 * 3);
}

// A pass works off at most 16 frames, then runs its ticks: a line that brings frames faster than
// they are done cannot hold the ticks and the watchdog's kick back.
TEST(FwApp, APassWorksOffAtMostSixteenFramesAndStillTicks) {
    g_hal = FakeHal{};
    g_hal.id = 3;
    fw_joint j;
    ASSERT_EQ(fw_app_init(&j), 1);
    for (int k = 0; k < 20; ++k)
        for (uint8_t b : {0xFF, 0xFF, 0x05, 0x02, 0x01, 0xF7}) g_hal.rx.push_back(b);  // READ 5: not ours
    g_hal.ticks = 1;
    EXPECT_EQ(fw_app_poll(&j), 1);
    EXPECT_EQ(g_hal.frames_done, 16);
    EXPECT_EQ(j.now, 1);
    EXPECT_EQ(g_hal.kicks, 1);
    fw_app_poll(&j);
    EXPECT_EQ(g_hal.frames_done, 20);
}

TEST(FwApp, AnIdOutsideTheTableIsRefusedWithTheMotorOff) {
    g_hal = FakeHal{};
    g_hal.id = 0;
    fw_joint j;
    EXPECT_EQ(fw_app_init(&j), 0);
    EXPECT_EQ(g_hal.duty, 0);
    EXPECT_EQ(g_hal.bridge, FW_BRIDGE_STOP);
}

}  // namespace
