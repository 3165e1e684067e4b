#include "controller/pid_controller.h"

#include <algorithm>

#include "common/math_constants.h"

namespace ehs::control {
namespace {
}

PidController::PidController(const config::PidGains& gains, double current_limit_ma,
                             double sample_time_s)
    : gains_(gains),
      limit_ma_(current_limit_ma),
      derivative_(kTwoPi * gains.derivative_filter_hz(), sample_time_s) {
  reset();
}

void PidController::reset() {
  derivative_.reset();
  derivative_.preload(0.0);
  integral_ = 0.0;
  last_error_ = 0.0;
  has_last_error_ = false;
}

ControlOutput PidController::update(const FilteredState& x, const ReferenceSample& ref,
                                    double dt_s) {
  const double e = ref.xd - x.x1;
  // No derivative kick on the first sample: the difference starts at zero.
  const double raw_rate = has_last_error_ ? (e - last_error_) / dt_s : 0.0;
  const double rate = derivative_.update(raw_rate);
  last_error_ = e;
  has_last_error_ = true;

  const double candidate_integral = integral_ + e * dt_s;
  const double pd = gains_.kp_ma_per_m() * e + gains_.kd_ma_s_per_m() * rate;
  double u = pd + gains_.ki_ma_per_m_s() * candidate_integral;
  const bool saturated_high = u > limit_ma_ && e > 0.0;
  const bool saturated_low = u < -limit_ma_ && e < 0.0;
  if (!saturated_high && !saturated_low) {
    integral_ = candidate_integral;
  } else {
    u = pd + gains_.ki_ma_per_m_s() * integral_;
  }

  ControlOutput out;
  out.u_unsaturated_ma = u;
  out.u_ma = std::clamp(u, -limit_ma_, limit_ma_);
  out.telemetry.z1 = -e;
  out.telemetry.z2 = x.x2 - ref.xd1;
  return out;
}

void PidController::take_over(const FilteredState& x, const ReferenceSample& ref,
                              double u_applied_ma) {
  // Preload so the first update reproduces u_applied: the derivative starts
  // from the measured error rate, the integrator carries the rest.
  const double e = ref.xd - x.x1;
  const double rate = ref.xd1 - x.x2;
  derivative_.reset();
  derivative_.preload(rate);
  last_error_ = e;
  has_last_error_ = true;
  const double pd = gains_.kp_ma_per_m() * e + gains_.kd_ma_s_per_m() * rate;
  integral_ = gains_.ki_ma_per_m_s() > 0.0 ? (u_applied_ma - pd) / gains_.ki_ma_per_m_s() : 0.0;
}

}  // namespace ehs::control
