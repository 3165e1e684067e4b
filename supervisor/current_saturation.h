#pragma once
// Current saturation, the last limiter before the valve:
//   u_out = clamp(u, -limit, +limit);  NaN -> 0 mA (never passes a NaN on).
// Whatever comes in, |u_out| <= limit and u_out is finite.

#include <cmath>

#include "supervisor/limited_value.h"

namespace ehs::supervisor {

class CurrentSaturation {
 public:
  // Throws std::invalid_argument unless limit_ma is finite and > 0.
  explicit CurrentSaturation(double limit_ma);

  LimitedValue enforce(double u_ma) const;

  double limit_ma() const { return limit_ma_; }

 private:
  double limit_ma_;
};

// Inline: the supervisor runs these on every sample.
inline LimitedValue CurrentSaturation::enforce(double u_ma) const {
  if (std::isnan(u_ma)) return {0.0, true};
  if (u_ma > limit_ma_) return {limit_ma_, true};
  if (u_ma < -limit_ma_) return {-limit_ma_, true};
  return {u_ma, false};
}

}  // namespace ehs::supervisor
