#include "sim/tracking_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehs::sim {
namespace {
constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kMillimetresPerMetre = 1e3;
constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;
constexpr double kSaturationTolerance = 1e-9;  // relative, for "at the limit"
}  // namespace

TrackingMetricsAccumulator::TrackingMetricsAccumulator(double frequency_hz, double settle_time_s,
                                                       double current_limit_ma)
    : omega_(kTwoPi * frequency_hz),
      settle_time_s_(settle_time_s),
      saturation_threshold_ma_(current_limit_ma * (1.0 - kSaturationTolerance)) {}

void TrackingMetricsAccumulator::add(double t, double xd, double x1, double u_applied_ma) {
  const double e = std::fabs(xd - x1);
  max_error_ = std::max(max_error_, e);
  sum_error_ += e;
  if (t >= settle_time_s_) max_error_settled_ = std::max(max_error_settled_, e);
  const double au = std::fabs(u_applied_ma);
  max_u_ = std::max(max_u_, au);
  if (au >= saturation_threshold_ma_) ++saturated_;
  if (omega_ > 0.0) {
    const double c = std::cos(omega_ * t), s = std::sin(omega_ * t);
    xd_cos_ += xd * c;
    xd_sin_ += xd * s;
    x1_cos_ += x1 * c;
    x1_sin_ += x1 * s;
  }
  ++n_;
}

TrackingMetrics TrackingMetricsAccumulator::result() const {
  TrackingMetrics m;
  m.samples = n_;
  if (n_ == 0) return m;
  m.max_error_mm = max_error_ * kMillimetresPerMetre;
  m.mean_error_mm = sum_error_ / static_cast<double>(n_) * kMillimetresPerMetre;
  m.max_error_after_settle_mm = max_error_settled_ * kMillimetresPerMetre;
  m.max_abs_u_ma = max_u_;
  m.saturated_percent = 100.0 * static_cast<double>(saturated_) / static_cast<double>(n_);
  if (omega_ > 0.0) {
    // x(t) ~ A sin(wt + p): sum x sin = A/2 cos p, sum x cos = A/2 sin p.
    const double phase_xd = std::atan2(xd_cos_, xd_sin_);
    const double phase_x1 = std::atan2(x1_cos_, x1_sin_);
    double lag = (phase_xd - phase_x1) * kDegreesPerRadian;
    while (lag > 180.0) lag -= 360.0;
    while (lag <= -180.0) lag += 360.0;
    m.phase_lag_deg = lag;
  } else {
    m.phase_lag_deg = std::numeric_limits<double>::quiet_NaN();
  }
  return m;
}

}  // namespace ehs::sim
