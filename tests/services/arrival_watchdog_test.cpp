#include "services/timing/arrival_watchdog.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(ArrivalWatchdog, CountsWholePeriodsWithoutArrival) {
  ArrivalWatchdog w(2 * kMs);
  w.on_arrival(0);
  w.on_arrival(1 * kMs);
  w.on_arrival(3 * kMs);  // gap 2 ms: not more than the period
  EXPECT_EQ(w.misses(), 0u);
  w.on_arrival(6 * kMs);  // gap 3 ms: one period missed
  EXPECT_EQ(w.misses(), 1u);
  w.on_arrival(16 * kMs);  // gap 10 ms: five periods
  EXPECT_EQ(w.misses(), 6u);
}

TEST(ArrivalWatchdog, OverdueOnlyAfterAFirstArrival) {
  ArrivalWatchdog w(2 * kMs);
  EXPECT_FALSE(w.overdue(100 * kMs));
  w.on_arrival(100 * kMs);
  EXPECT_FALSE(w.overdue(102 * kMs));
  EXPECT_TRUE(w.overdue(102 * kMs + 1));
  EXPECT_EQ(w.last_arrival_ns(), 100 * kMs);
}

TEST(ArrivalWatchdog, RejectsNonPositivePeriod) {
  EXPECT_THROW(ArrivalWatchdog(0), std::invalid_argument);
}

}  // namespace
}  // namespace ehs::services
