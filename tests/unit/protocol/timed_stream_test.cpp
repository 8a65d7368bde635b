// Timed packet streams (timed_stream.hpp, docs/cli.md "Timed packets"): a stream is timed
// throughout or not at all, times never go backwards, and a packet is due its time after the
// first timed one.
#include <gtest/gtest.h>

#include "arm/protocol/timed_stream.hpp"

using arm::motion::TimedStream;

TEST(TimedStream, DueTimesCountFromTheFirstTimedPacket) {
    TimedStream s;
    EXPECT_FALSE(s.admit(20.0, true));
    EXPECT_EQ(s.due_ns(20.0), 0);
    EXPECT_FALSE(s.admit(40.0, true));
    EXPECT_EQ(s.due_ns(40.0), 20'000'000);  // 20 ms later
    EXPECT_FALSE(s.admit(40.0, true));      // two packets of one record share its time
    EXPECT_FALSE(s.admit(1520.5, true));
    EXPECT_EQ(s.due_ns(1520.5), 1'500'500'000);
}

TEST(TimedStream, TimesMustNotGoBackwards) {
    TimedStream s;
    EXPECT_FALSE(s.admit(60.0, true));
    const auto e = s.admit(40.0, true);
    ASSERT_TRUE(e);
    EXPECT_EQ(*e, "t=40 is before the previous packet's t=60 (times must not go backwards)");
    EXPECT_FALSE(s.admit(60.0, true));  // the refused packet left the stream as it was
}

TEST(TimedStream, JointPacketsAreAllTimedOrNone) {
    TimedStream timed;
    EXPECT_FALSE(timed.admit(0.0, true));
    EXPECT_FALSE(timed.admit(std::nullopt, false));  // a PING or READ between moves: untimed is fine
    auto e = timed.admit(std::nullopt, true);
    ASSERT_TRUE(e);
    EXPECT_NE(e->find("without t=MS in a timed stream"), std::string::npos) << *e;

    TimedStream untimed;
    EXPECT_FALSE(untimed.admit(std::nullopt, true));
    EXPECT_FALSE(untimed.admit(std::nullopt, true));
    e = untimed.admit(5.0, true);
    ASSERT_TRUE(e);
    EXPECT_NE(e->find("a joint packet with t=5 after joint packets without one"), std::string::npos) << *e;
    EXPECT_FALSE(untimed.admit(5.0, false));  // a timed PING sets no goal: allowed
}
