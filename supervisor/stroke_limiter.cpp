#include "supervisor/stroke_limiter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehs::supervisor {

StrokeLimiter::StrokeLimiter(const config::StrokeLimit& config)
    : enabled_(config.enabled()),
      min_m_(config.min_position_m()),
      max_m_(config.max_position_m()),
      a_brake_(config.braking_deceleration_m_per_s2()),
      t_reaction_(config.reaction_time_s()),
      i_brake_(config.braking_current_ma()),
      band_m_(config.push_out_band_m()) {}

double StrokeLimiter::stopping_distance(double speed) const {
  return speed * t_reaction_ + speed * speed / (2.0 * a_brake_);
}

LimitedValue StrokeLimiter::enforce(double u_ma, double x1, double x2) const {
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
