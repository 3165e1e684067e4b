#include "supervisor/slew_rate_limiter.h"

#include <algorithm>
#include <cmath>

namespace ehs::supervisor {

SlewRateLimiter::SlewRateLimiter(const config::SlewRateLimit& config)
    : enabled_(config.enabled()), max_rate_ma_per_s_(config.max_rate_ma_per_s()) {}

LimitedValue SlewRateLimiter::enforce(double u_ma, double u_previous_ma, double dt_s) const {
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
