// The pacer of timed streams (timed_pacer.hpp) waits on the transport's clock and on the steady
// clock both: a simulated transport's clock jumps, the wall clock still passes; a time of the
// steady clock itself (wait_until_steady) moves the transport's clock by the same span.
#include <gtest/gtest.h>

#include <chrono>

#include "arm/transport/fd_io.hpp"
#include "arm/transport/timed_pacer.hpp"

namespace arm {
namespace {

// A transport with a simulated clock only: pause() moves it, nothing else.
class ClockOnly final : public Transport {
public:
    IoResult write(std::span<const std::uint8_t> b) override { return {IoStatus::ok, b.size(), {}}; }
    IoResult read(std::span<std::uint8_t>, Nanos) override { return {IoStatus::timeout, 0, {}}; }
    IoResult discard_input() override { return {}; }
    Nanos now() const override { return now_; }
    void pause(Nanos ns) override { now_ += ns; }
    const std::string& name() const override { return name_; }
    int baud() const override { return 1000000; }

    Nanos now_ = 5'000'000'000;  // any start: the pacer counts from its first call

private:
    std::string name_ = "clock";
};

TEST(TimedPacer, WaitsOnBothClocks) {
    ClockOnly t;
    TimedPacer p(t);
    const auto wall0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(p.wait_until(0));  // the first packet goes at once and starts the clocks
    EXPECT_EQ(t.now_, 5'000'000'000);
    EXPECT_TRUE(p.wait_until(120'000'000));
    EXPECT_EQ(t.now_, 5'120'000'000);  // the simulated clock reached the due time exactly
    EXPECT_GE(std::chrono::steady_clock::now() - wall0, std::chrono::milliseconds(120));
    EXPECT_TRUE(p.wait_until(100'000'000));  // already past: no wait
    EXPECT_EQ(t.now_, 5'120'000'000);
}

// A time of the steady clock (arm-send --clock monotonic): waited for on the steady clock, and
// the transport's clock advanced by the span the wait had left when it began: more than 0 (the
// simulated servos move meanwhile) and at most the 300 ms asked. A time already past: at once,
// neither clock moved.
TEST(TimedPacer, ASteadyTimeIsWaitedOnTheTransportsClockToo) {
    ClockOnly t;
    TimedPacer p(t);
    const Nanos due = detail::steady_now() + 300'000'000;
    EXPECT_TRUE(p.wait_until_steady(due));
    EXPECT_GE(detail::steady_now(), due);
    EXPECT_GT(t.now_, 5'000'000'000);
    EXPECT_LE(t.now_, 5'300'000'000);
    const Nanos after = t.now_;
    EXPECT_TRUE(p.wait_until_steady(due - 1'000'000'000));
    EXPECT_EQ(t.now_, after);
    EXPECT_FALSE(p.wait_until_steady(detail::steady_now() + 3'600'000'000'000, [] { return true; }));  // stopped
}

TEST(TimedPacer, AStopEndsTheWait) {
    ClockOnly t;
    TimedPacer p(t);
    EXPECT_TRUE(p.wait_until(0));
    const auto wall0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(p.wait_until(3'600'000'000'000, [] { return true; }));  // an hour away
    EXPECT_LT(std::chrono::steady_clock::now() - wall0, std::chrono::seconds(10));
}

}  // namespace
}  // namespace arm
