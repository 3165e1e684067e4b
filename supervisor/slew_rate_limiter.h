#pragma once
// Slew-rate limit on the valve current (SlewRateLimit in idl/ehs_supervisor.proto):
//   |u_out - u_prev| <= max_rate * dt
// where u_prev is the command written at the previous step and dt the time
// since. Off by default (see the proto for why). Applied only to controller
// requests: entering the safe state and the stroke limiter's braking are never
// slowed down.

#include <algorithm>
#include <cmath>

#include "idl/ehs_supervisor.pb.h"
#include "supervisor/limited_value.h"

namespace ehs::supervisor {

class SlewRateLimiter {
 public:
  explicit SlewRateLimiter(const config::SlewRateLimit& config);

  // dt_s <= 0 allows no change. A NaN u_ma gives 0 mA (limited).
  LimitedValue enforce(double u_ma, double u_previous_ma, double dt_s) const;

 private:
  bool enabled_;
  double max_rate_ma_per_s_;
};

// Inline: the supervisor runs these on every sample.
inline LimitedValue SlewRateLimiter::enforce(double u_ma, double u_previous_ma, double dt_s) const {
  if (!enabled_) return {u_ma, false};
  if (std::isnan(u_ma)) return {0.0, true};
  const double step = max_rate_ma_per_s_ * std::max(dt_s, 0.0);
  const double lo = u_previous_ma - step;
  const double hi = u_previous_ma + step;
  if (u_ma > hi) return {hi, true};
  if (u_ma < lo) return {lo, true};
  return {u_ma, false};
}

}  // namespace ehs::supervisor
