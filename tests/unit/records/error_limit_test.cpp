// How many errors an input stream shows (records/error_limit.hpp): the first 20, then one line
// counting the rest at the stream's end, and each stream counted on its own.
#include "arm/records/error_limit.hpp"

#include <gtest/gtest.h>

using namespace arm::records;

TEST(ErrorLimit, ShowsTheFirstTwentyAndCountsTheRest) {
    ErrorLimit limit;
    int shown = 0;
    for (int i = 0; i < 57; ++i) shown += limit.admit();
    EXPECT_EQ(shown, 20);
    EXPECT_EQ(limit.errors(), 57);
    EXPECT_EQ(limit.hidden(), 37);
    EXPECT_EQ(limit.end_stream("standard input"), "... 37 more errors on standard input not shown");
    // The next stream starts with none: its first error is shown again.
    EXPECT_EQ(limit.errors(), 0);
    EXPECT_TRUE(limit.admit());
}

TEST(ErrorLimit, NoSummaryWhenNothingWasHidden) {
    ErrorLimit limit;
    for (int i = 0; i < 20; ++i) EXPECT_TRUE(limit.admit());
    EXPECT_EQ(limit.end_stream("a.hex"), std::nullopt);
    for (int i = 0; i < 21; ++i) limit.admit();
    EXPECT_EQ(limit.end_stream("a.hex"), "... 1 more error on a.hex not shown");
}

TEST(ErrorLimit, LineErrorsAndStreamNamesArePrintable) {
    EXPECT_EQ(line_error(3, "'\x1b[2J' is not a number"), "line 3: '\\x1B[2J' is not a number");
    ErrorLimit limit;
    for (int i = 0; i < 22; ++i) limit.admit();
    EXPECT_EQ(limit.end_stream("cap\n.log"), "... 2 more errors on cap\\x0A.log not shown");
}
