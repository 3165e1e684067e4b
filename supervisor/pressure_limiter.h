#pragma once
// Chamber pressure limits (PressureLimit in idl/ehs_supervisor.proto).
// u > 0 feeds chamber 1 from the supply and drains chamber 2 to the return
// (model doc eq. 3), so:
//   p1 >= p_max or p2 < p_min  ->  u <= 0
//   p2 >= p_max or p1 < p_min  ->  u >= 0
// Both at once -> u = 0. A NaN u_ma or non-finite pressures give 0 mA (limited).

#include <algorithm>
#include <cmath>
#include <limits>

#include "idl/ehs_supervisor.pb.h"
#include "supervisor/limited_value.h"

namespace ehs::supervisor {

class PressureLimiter {
 public:
  explicit PressureLimiter(const config::PressureLimit& config);

  LimitedValue enforce(double u_ma, double p1_pa, double p2_pa) const;

 private:
  bool enabled_;
  double max_pa_;
  double min_pa_;
};

// Inline: the supervisor runs these on every sample.
inline LimitedValue PressureLimiter::enforce(double u_ma, double p1, double p2) const {
  if (!enabled_) return {u_ma, false};
  if (std::isnan(u_ma) || !std::isfinite(p1) || !std::isfinite(p2)) return {0.0, true};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double hi = (p1 >= max_pa_ || p2 < min_pa_) ? 0.0 : kInf;
  const double lo = (p2 >= max_pa_ || p1 < min_pa_) ? 0.0 : -kInf;
  const double out = std::clamp(u_ma, lo, hi);
  return {out, out != u_ma};
}

}  // namespace ehs::supervisor
