// The Table 1 metrics on signals whose answer is known in closed form.

#include <cmath>

#include <gtest/gtest.h>

#include "sim/tracking_metrics.h"

namespace ehs::sim {
namespace {

TEST(TrackingMetrics, LagOfADelayedSineAndErrorStatistics) {
  const double f = 0.1, w = 2 * M_PI * f, a = 0.05, lag_deg = 2.0;
  const double lag = lag_deg * M_PI / 180.0;
  TrackingMetricsAccumulator acc(f, 1.0, 10.0);
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 1e-3;
    acc.add(t, a * std::sin(w * t), a * std::sin(w * t - lag), k % 4 == 0 ? 10.0 : 1.0);
  }
  const TrackingMetrics m = acc.result();
  EXPECT_NEAR(m.phase_lag_deg, lag_deg, 1e-3);
  // |e| = 2 a sin(lag/2) |cos(w t - lag/2)|: max 2 a sin(lag/2), mean (2/pi) of it.
  const double peak_mm = 2 * a * std::sin(lag / 2) * 1e3;
  EXPECT_NEAR(m.max_error_mm, peak_mm, 1e-3 * peak_mm);
  EXPECT_NEAR(m.mean_error_mm, 2 / M_PI * peak_mm, 1e-3 * peak_mm);
  EXPECT_NEAR(m.saturated_percent, 25.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.max_abs_u_ma, 10.0);
  EXPECT_EQ(m.samples, 20000u);
}

TEST(TrackingMetrics, SettleWindowExcludesTheStart) {
  TrackingMetricsAccumulator acc(0.0, 1.0, 10.0);
  acc.add(0.0, 0.0, 0.003, 0.0);
  acc.add(1.0, 0.0, 0.0001, 0.0);
  const auto m = acc.result();
  EXPECT_NEAR(m.max_error_mm, 3.0, 1e-12);
  EXPECT_NEAR(m.max_error_after_settle_mm, 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(m.phase_lag_deg));  // no reference frequency
}

}  // namespace
}  // namespace ehs::sim
