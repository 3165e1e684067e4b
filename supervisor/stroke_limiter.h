#pragma once
// Soft stroke limits with the braking distance taken into account
// (StrokeLimit in idl/ehs_supervisor.proto, docs/supervisor.md).
//
// With v the velocity toward a limit (0 when moving away), the piston would
// stop, braking at the configured conservative deceleration a_brake after the
// reaction time t_r, at
//   x_stop = x1 + sign * (v*t_r + v^2/(2*a_brake)).
// When x_stop reaches the upper limit x_max while moving out (x2 > 0), the
// command is at most -braking_current (active braking). Otherwise, when x_stop
// is within push_out_band of x_max, the command is at most 0 (it may pull back
// in, never push further out). Mirrored at x_min. If both
// limits claim the command (a window narrower than the braking distance), the
// one the piston is moving toward wins.
// A positive current extends the piston (model doc eq. 3).

#include <algorithm>
#include <cmath>
#include <limits>

#include "idl/ehs_supervisor.pb.h"
#include "supervisor/limited_value.h"

namespace ehs::supervisor {

class StrokeLimiter {
 public:
  explicit StrokeLimiter(const config::StrokeLimit& config);

  // x1: position from mid-stroke, m; x2: velocity, m/s. A NaN u_ma or a
  // non-finite x1 or x2 gives 0 mA (limited).
  LimitedValue enforce(double u_ma, double x1_m, double x2_m_per_s) const;

 private:
  double stopping_distance(double speed_m_per_s) const;

  bool enabled_;
  double min_m_;
  double max_m_;
  double a_brake_;
  double t_reaction_;
  double i_brake_;
  double band_m_;
};

// Inline: the supervisor runs these on every sample.
inline double StrokeLimiter::stopping_distance(double speed) const {
  return speed * t_reaction_ + speed * speed / (2.0 * a_brake_);
}

inline LimitedValue StrokeLimiter::enforce(double u_ma, double x1, double x2) const {
  if (!enabled_) return {u_ma, false};
  if (std::isnan(u_ma) || !std::isfinite(x1) || !std::isfinite(x2)) return {0.0, true};

  constexpr double kInf = std::numeric_limits<double>::infinity();
  double hi = kInf;   // upper bound on u from the upper limit
  double lo = -kInf;  // lower bound on u from the lower limit
  const double stop_up = x1 + stopping_distance(std::max(x2, 0.0));
  const double stop_down = x1 - stopping_distance(std::max(-x2, 0.0));
  if (stop_up >= max_m_ && x2 > 0.0) {
    hi = -i_brake_;
  } else if (stop_up >= max_m_ - band_m_) {
    hi = 0.0;
  }
  if (stop_down <= min_m_ && x2 < 0.0) {
    lo = i_brake_;
  } else if (stop_down <= min_m_ + band_m_) {
    lo = 0.0;
  }

  const double out = lo > hi ? (x2 > 0.0 ? hi : x2 < 0.0 ? lo : 0.0) : std::clamp(u_ma, lo, hi);
  return {out, out != u_ma};
}

}  // namespace ehs::supervisor
