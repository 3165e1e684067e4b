// The Table 1 metrics on signals whose answer is known in closed form.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "run/tracking_metrics.h"

namespace ehs::run {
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

// The lag from Fourier sums taken with std::cos/std::sin at every sample, as
// the reference for the accumulator's rotated phase.
double direct_lag_deg(const std::vector<double>& t, double w, double lag) {
  double xc = 0, xs = 0, yc = 0, ys = 0;
  for (double tk : t) {
    const double xd = std::sin(w * tk), x1 = std::sin(w * tk - lag);
    xc += xd * std::cos(w * tk);
    xs += xd * std::sin(w * tk);
    yc += x1 * std::cos(w * tk);
    ys += x1 * std::sin(w * tk);
  }
  return (std::atan2(xc, xs) - std::atan2(yc, ys)) * 180.0 / M_PI;
}

double accumulated_lag_deg(const std::vector<double>& t, double f, double lag) {
  TrackingMetricsAccumulator acc(f, 0.0, 10.0);
  const double w = 2 * M_PI * f;
  for (double tk : t) acc.add(tk, std::sin(w * tk), std::sin(w * tk - lag), 0.0);
  return acc.result().phase_lag_deg;
}

// Irregular sampling: steps that change (1 ms, 2 ms, 0.5 ms), a gap, a
// repeated time. The rotation must follow every change of step.
TEST(TrackingMetrics, PhaseFollowsIrregularSampleTimes) {
  const double f = 0.7, lag = 3.0 * M_PI / 180.0;
  std::vector<double> t;
  double tk = 0.0;
  for (int k = 0; k < 30000; ++k) {
    t.push_back(tk);
    if (k == 12345) t.push_back(tk);  // the same time twice
    tk += k % 3 == 0 ? 1e-3 : k % 3 == 1 ? 2e-3 : 0.5e-3;
    if (k == 20000) tk += 0.3337;  // a gap
  }
  const double w = 2 * M_PI * f;
  EXPECT_NEAR(accumulated_lag_deg(t, f, lag), direct_lag_deg(t, w, lag), 1e-9);
}

// A long uniform run (10^6 samples, 5 Hz, t = k*T as the loops compute it):
// the rotated phase stays within 1e-9 degrees of sincos at every sample.
TEST(TrackingMetrics, RotatedPhaseStaysAccurateOverALongRun) {
  const double f = 5.0, lag = 2.0 * M_PI / 180.0;
  std::vector<double> t(1000000);
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = static_cast<double>(k) * 1e-3;
  const double w = 2 * M_PI * f;
  const double direct = direct_lag_deg(t, w, lag);
  EXPECT_NEAR(direct, 2.0, 1e-3);
  EXPECT_NEAR(accumulated_lag_deg(t, f, lag), direct, 1e-9);
}

}  // namespace
}  // namespace ehs::run
