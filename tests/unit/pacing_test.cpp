// What arm-bus-sim --pace learns (transport/pacing.hpp): the wake-up margin and the choice of
// how to hand a reply over. Neither decides when a byte may arrive (sim_test.cpp and
// tests/cli/arm-bus-sim_test.sh check that no byte comes early); these check the learning.
#include <gtest/gtest.h>

#include "transport/pacing.hpp"

namespace arm::detail {
namespace {

TEST(WakeLateness, MarginSettlesOnASteadyLatenessAndIsCapped) {
    WakeLateness w;
    EXPECT_EQ(w.margin(), 0) << "nothing learnt, nothing spent";
    for (int i = 0; i < 200; ++i) w.observe(30'000);
    // Mean converges to 30 µs (integer steps of 1/8 stop within 8 ns of it), the deviation to 0.
    EXPECT_NEAR(static_cast<double>(w.margin()), 30'000.0, 100.0);
    // A preempted wake-up (10 ms) counts as kMaxSpin, and the margin never exceeds it.
    for (int i = 0; i < 50; ++i) w.observe(10'000'000);
    EXPECT_EQ(w.margin(), kMaxSpin);
    // Early wake-ups (a clock step) count as 0, never as a negative margin.
    WakeLateness e;
    for (int i = 0; i < 10; ++i) e.observe(-50'000);
    EXPECT_EQ(e.margin(), 0);
}

TEST(WakeLateness, SpreadWidensTheMargin) {
    WakeLateness steady, spread;
    for (int i = 0; i < 400; ++i) {
        steady.observe(30'000);
        spread.observe(i % 2 ? 20'000 : 40'000);  // the same mean, ±10 µs
    }
    EXPECT_GT(spread.margin(), steady.margin() + 20'000) << "mean + 4 deviations";
    EXPECT_LE(spread.margin(), kMaxSpin);
}

TEST(DeliveryChooser, TriesBothThenKeepsTheFasterAndExplores) {
    DeliveryChooser c;
    EXPECT_FALSE(c.pick()) << "whole first";
    c.observe(false, 50'000);
    EXPECT_TRUE(c.pick()) << "then early, to measure it";
    c.observe(true, 80'000);
    // Whole is faster: kept, except every kExploreEvery-th pick.
    int early = 0;
    for (unsigned i = 0; i < 10 * DeliveryChooser::kExploreEvery; ++i) early += c.pick();
    EXPECT_EQ(early, 10);
    // The client moves: early gets faster in the explorations, and the choice follows.
    for (int i = 0; i < 40; ++i) c.observe(true, 20'000);
    EXPECT_LT(c.average(true), c.average(false));
    int whole = 0;
    for (unsigned i = 0; i < 10 * DeliveryChooser::kExploreEvery; ++i) whole += !c.pick();
    EXPECT_EQ(whole, 10);
}

TEST(DeliveryChooser, IgnoresTurnaroundsThatMeasureNothing) {
    DeliveryChooser c;
    c.observe(false, DeliveryChooser::kMaxTurnaround + 1);  // the client paused
    c.observe(false, -1);
    EXPECT_FALSE(c.pick()) << "whole is still unmeasured";
    c.observe(false, 40'000);
    EXPECT_EQ(c.average(false), 40'000);
    EXPECT_TRUE(c.pick());
}

}  // namespace
}  // namespace arm::detail
