#pragma once
// The 7th-order smooth step s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 on
// [0, 1] (0 before, 1 after) and its derivatives with respect to tau: zero
// velocity, acceleration and jerk at both ends, so anything built on it is C3
// (the backstepping design needs xd in C3, model doc section 3).

#include <algorithm>

namespace ehs::control {

struct SmoothStep {
  double s = 0.0, ds = 0.0, d2s = 0.0, d3s = 0.0;
};

inline SmoothStep smooth_step7(double tau) {
  SmoothStep r;
  if (tau <= 0.0) return r;
  if (tau >= 1.0) {
    r.s = 1.0;
    return r;
  }
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau, t6 = t5 * tau,
               t7 = t6 * tau;
  r.s = 35 * t4 - 84 * t5 + 70 * t6 - 20 * t7;
  r.ds = 140 * t3 - 420 * t4 + 420 * t5 - 140 * t6;
  r.d2s = 420 * t2 - 1680 * t3 + 2100 * t4 - 840 * t5;
  r.d3s = 840 * tau - 5040 * t2 + 8400 * t3 - 4200 * t4;
  return r;
}

}  // namespace ehs::control
