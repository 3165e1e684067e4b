#pragma once
// Sliding-mode observer of d(xb3)/dt (model doc section 3):
//   w1' = rho sign(xb3 - w1),  rho = beta exp(c |xb3 - w1|)
//   xb3dot_hat = rho sign(xb3 - w1) through the low-pass 1/(s/tau + 1)
// Discretised with Euler at T, with two guards found necessary: the exponent
// c|e| is capped (rho cannot overflow at a load step), and the injection is
// capped so |v| T <= |e| (w1 never overshoots xb3, no numerical chatter).

#include "controller/low_pass_filter.h"

namespace ehs::control {

struct SlidingModeObserverParams {
  double beta = 1.0;           // base gain, m/s^3
  double exponent_gain = 0.3;  // c, s^2/m
  double exponent_cap = 30.0;  // max of c|e|
  double filter_tau_rad_s = 10.0;
};

class SlidingModeObserver {
 public:
  SlidingModeObserver(const SlidingModeObserverParams& p, double sample_time_s);

  // One sample: returns the filtered estimate of d(xb3)/dt.
  double update(double xb3);
  double estimate() const { return filter_.value(); }
  // The observer's internal copy w1 of xb3.
  double tracked() const { return w1_; }
  void reset();
  // Start tracking xb3 from its current value with a zero rate estimate.
  void reset_to(double xb3);

 private:
  SlidingModeObserverParams p_;
  double dt_;
  LowPassFilter filter_;
  double w1_ = 0.0;
  bool primed_ = false;
};

}  // namespace ehs::control
