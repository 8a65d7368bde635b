// LatencyStats (base/latency_stats.hpp): the nearest-rank percentiles worked by hand.
#include <gtest/gtest.h>

#include "arm/base/latency_stats.hpp"

namespace arm {
namespace {

// Sorted 1 2 3 4 5: the median is the ceil(0.5 x 5) = 3rd, p99 the ceil(4.95) = 5th, p21 the
// ceil(1.05) = 2nd, p20 exactly the 1st; the order they came in does not matter.
TEST(LatencyStats, NearestRankPercentiles) {
    LatencyStats s;
    EXPECT_EQ(s.percentile(0.5), 0) << "none yet";
    for (Nanos v : {5, 1, 4, 2, 3}) s.add(v);
    EXPECT_EQ(s.count(), 5);
    EXPECT_EQ(s.percentile(0), 1);
    EXPECT_EQ(s.percentile(0.2), 1);
    EXPECT_EQ(s.percentile(0.21), 2);
    EXPECT_EQ(s.percentile(0.5), 3);
    EXPECT_EQ(s.percentile(0.99), 5);
    EXPECT_EQ(s.percentile(1), 5);
}

}  // namespace
}  // namespace arm
