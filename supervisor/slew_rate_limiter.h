#pragma once
// Slew-rate limit on the valve current (SlewRateLimit in idl/ehs_supervisor.proto):
//   |u_out - u_prev| <= max_rate * dt
// where u_prev is the command written at the previous step and dt the time
// since. Off by default (see the proto for why). Applied only to controller
// requests: entering the safe state and the stroke limiter's braking are never
// slowed down.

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

}  // namespace ehs::supervisor
