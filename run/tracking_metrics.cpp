#include "run/tracking_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/math_constants.h"
#include "common/number_text.h"

namespace ehs::run {
namespace {
constexpr double kMillimetresPerMetre = 1e3;
constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;
constexpr double kSaturationTolerance = 1e-9;  // relative, for "at the limit"
// The Fourier sums rotate cos/sin(omega t) from sample to sample (4 products
// instead of a sincos per sample) while t advances by the same step, within
// this relative tolerance (k*T - (k-1)*T differs from T in the last bits) ...
constexpr double kStepTolerance = 1e-9;
// ... and recompute them directly this often, so the rotation's rounding
// (about 1e-16 per sample) never accumulates past ~1e-13.
constexpr int kResyncSamples = 1024;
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
    advance_phase(t);
    xd_cos_ += xd * cos_;
    xd_sin_ += xd * sin_;
    x1_cos_ += x1 * cos_;
    x1_sin_ += x1 * sin_;
  }
  ++n_;
}

void TrackingMetricsAccumulator::advance_phase(double t) {
  const double step = t - t_prev_;
  t_prev_ = t;
  const bool same_step = std::fabs(step - step_) <= kStepTolerance * std::fabs(step_);
  if (since_sync_ > 0 && since_sync_ < kResyncSamples && same_step) {
    // Rotate by omega*step: cos(a + d) = cos a cos d - sin a sin d, etc.
    const double c = cos_ * step_cos_ - sin_ * step_sin_;
    sin_ = sin_ * step_cos_ + cos_ * step_sin_;
    cos_ = c;
    ++since_sync_;
    return;
  }
  cos_ = std::cos(omega_ * t);
  sin_ = std::sin(omega_ * t);
  if (since_sync_ > 0 && !same_step) {
    step_ = step;
    step_cos_ = std::cos(omega_ * step);
    step_sin_ = std::sin(omega_ * step);
  }
  since_sync_ = 1;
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

std::string metrics_line(const std::string& scenario, const std::string& law,
                         const TrackingMetrics& m) {
  char text[256];
  std::snprintf(text, sizeof text,
                ": M = %.4f mm, mu = %.5f mm, phi = %.4f deg, M after settle = %.4f mm, "
                "max|u| = %.3f mA, saturated = %.2f %%",
                m.max_error_mm, m.mean_error_mm, m.phase_lag_deg, m.max_error_after_settle_mm,
                m.max_abs_u_ma, m.saturated_percent);
  return scenario + " " + law + text;
}

std::string exact_metrics_line(const TrackingMetrics& m) {
  return "exact: M=" + exact_number(m.max_error_mm) + " mu=" + exact_number(m.mean_error_mm) +
         " phi=" + exact_number(m.phase_lag_deg);
}

}  // namespace ehs::run
