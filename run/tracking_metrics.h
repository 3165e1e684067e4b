#pragma once
// The paper's Table 1 metrics, accumulated one sample at a time so the same
// code serves ehs-sim, the distributed rig and recordings:
//   M   = max |e| (mm), e = xd - x1
//   mu  = mean |e| (mm)
//   phi = tracking lag (degrees): phase of xd minus phase of x1 at the
//         reference frequency, from their Fourier coefficients over the run
// plus what a valve engineer also asks for: max |u|, share of samples at the
// current limit, and max |e| after the initial transient.

#include <cstdint>
#include <string>

namespace ehs::run {

struct TrackingMetrics {
  double max_error_mm = 0.0;               // M
  double mean_error_mm = 0.0;              // mu
  double phase_lag_deg = 0.0;              // phi (NaN when the reference is not periodic)
  double max_error_after_settle_mm = 0.0;  // max |e| for t >= settle time
  double max_abs_u_ma = 0.0;
  double saturated_percent = 0.0;          // samples with |u| at the current limit
  std::uint64_t samples = 0;
};

// "<scenario> <law>: M = 0.1234 mm, mu = ..., saturated = 0.00 %": the line
// ehs-sim run and ehs-rig run print.
std::string metrics_line(const std::string& scenario, const std::string& law,
                         const TrackingMetrics& m);
// "exact: M=... mu=... phi=...", numbers that read back to the same bits
// (tests compare the rig with ehs-sim through it).
std::string exact_metrics_line(const TrackingMetrics& m);

class TrackingMetricsAccumulator {
 public:
  // frequency_hz: the reference fundamental (0 = no phase metric);
  // settle_time_s: start of the "after the transient" window;
  // current_limit_ma: |u| at or above it (within a relative 1e-9) counts as saturated.
  TrackingMetricsAccumulator(double frequency_hz, double settle_time_s, double current_limit_ma);

  void add(double t, double xd, double x1, double u_applied_ma);
  TrackingMetrics result() const;

 private:
  double omega_;
  double settle_time_s_;
  double saturation_threshold_ma_;
  double max_error_ = 0.0, sum_error_ = 0.0, max_error_settled_ = 0.0, max_u_ = 0.0;
  std::uint64_t n_ = 0, saturated_ = 0;
  double xd_cos_ = 0.0, xd_sin_ = 0.0, x1_cos_ = 0.0, x1_sin_ = 0.0;
  // cos and sin of omega*t for the newest sample, and the rotation by the
  // step between samples that carries them on (tracking_metrics.cpp).
  void advance_phase(double t);
  double cos_ = 1.0, sin_ = 0.0, t_prev_ = 0.0, step_ = 0.0, step_cos_ = 1.0, step_sin_ = 0.0;
  int since_sync_ = 0;  // samples since cos_, sin_ were computed directly; 0 = never
};

}  // namespace ehs::run
