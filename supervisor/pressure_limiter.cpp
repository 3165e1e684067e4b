#include "supervisor/pressure_limiter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehs::supervisor {

PressureLimiter::PressureLimiter(const config::PressureLimit& config)
    : enabled_(config.enabled()),
      max_pa_(config.max_pressure_pa()),
      min_pa_(config.min_pressure_pa()) {}

LimitedValue PressureLimiter::enforce(double u_ma, double p1, double p2) const {
  if (!enabled_) return {u_ma, false};
  if (std::isnan(u_ma) || !std::isfinite(p1) || !std::isfinite(p2)) return {0.0, true};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double hi = (p1 >= max_pa_ || p2 < min_pa_) ? 0.0 : kInf;
  const double lo = (p2 >= max_pa_ || p1 < min_pa_) ? 0.0 : -kInf;
  const double out = std::clamp(u_ma, lo, hi);
  return {out, out != u_ma};
}

}  // namespace ehs::supervisor
