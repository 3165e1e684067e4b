#include "services/timing/latency_histogram.h"

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

constexpr std::int64_t kUs = 1000;

TEST(LatencyHistogram, EmptyReportsZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile_ns(0.5), 0);
}

TEST(LatencyHistogram, MicrosecondResolutionBelowOneMillisecond) {
  LatencyHistogram h;
  for (int us = 1; us <= 100; ++us) h.add(us * kUs + 300);  // 1.3 .. 100.3 us
  // The 50th of 100 values is 50.3 us: its bin is [50, 51) us.
  EXPECT_EQ(h.percentile_ns(0.5), 51 * kUs);
  EXPECT_EQ(h.percentile_ns(0.99), 100 * kUs);
  EXPECT_EQ(h.percentile_ns(1.0), 100 * kUs + 300);  // capped by the exact maximum
  EXPECT_EQ(h.max_ns(), 100 * kUs + 300);
}

TEST(LatencyHistogram, CoarserBinsAboveOneMillisecondAreNeverOptimistic) {
  LatencyHistogram h;
  h.add(1234 * kUs);  // in the 10 us decade: bin [1230, 1240) us
  h.add(56789 * kUs);  // in the 100 us decade: bin [56700, 56800) us
  h.add(2'000'000 * kUs);  // 2 s: overflow, reported as the maximum
  EXPECT_EQ(h.percentile_ns(0.3), 1240 * kUs);
  EXPECT_EQ(h.percentile_ns(0.6), 56800 * kUs);
  EXPECT_EQ(h.percentile_ns(1.0), 2'000'000 * kUs);
}

TEST(LatencyHistogram, NegativeAgesCountInTheFirstBin) {
  LatencyHistogram h;
  h.add(-5 * kUs);
  h.add(10 * kUs);
  EXPECT_EQ(h.count(), 2u);
  EXPECT_EQ(h.percentile_ns(0.5), 1 * kUs);
}

}  // namespace
}  // namespace ehs::services
