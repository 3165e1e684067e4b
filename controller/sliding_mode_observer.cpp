#include "controller/sliding_mode_observer.h"

#include <algorithm>
#include <cmath>

namespace ehs::control {

SlidingModeObserver::SlidingModeObserver(const SlidingModeObserverParams& p, double sample_time_s)
    : p_(p), dt_(sample_time_s), filter_(p.filter_tau_rad_s, sample_time_s) {
  reset();
}

void SlidingModeObserver::reset() {
  filter_.reset();
  filter_.preload(0.0);
  w1_ = 0.0;
  primed_ = false;
}

void SlidingModeObserver::reset_to(double xb3) {
  reset();
  w1_ = xb3;
  primed_ = true;
}

double SlidingModeObserver::update(double xb3) {
  if (!primed_) reset_to(xb3);
  const double e = xb3 - w1_;
  const double magnitude = std::fabs(e);
  const double rho = p_.beta * std::exp(std::min(p_.exponent_gain * magnitude, p_.exponent_cap));
  // |v| T <= |e|: the discrete injection may close the gap but never overshoot it.
  const double speed = std::min(rho, magnitude / dt_);
  // speed * sign(e), 0 for e = 0 (or NaN). The sign of e chatters from sample
  // to sample (a sliding mode), so it is copied onto speed rather than
  // branched on; only e = 0 is tested, and it is rare.
  const double v = std::islessgreater(e, 0.0) ? std::copysign(speed, e) : 0.0;
  w1_ += v * dt_;
  return filter_.update(v);
}

}  // namespace ehs::control
