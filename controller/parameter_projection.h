#pragma once
// Discontinuous projection for the adaptation laws (model doc section 3):
//   Proj_i(v) = 0 if (a_i == a_max,i and v_i > 0) or (a_i == a_min,i and v_i < 0), else v_i
// Applied to an Euler step of length T, which could overshoot a bound inside
// one step; the discrete form therefore clamps the stepped estimate to the box,
// which is the same rule evaluated at the end of the step.

#include <algorithm>

#include "controller/model_coefficients.h"

namespace ehs::control {

struct ParameterBox {
  Vec3 lower{};
  Vec3 upper{};

  // Box of +-fraction around each nominal component (sign-aware).
  static ParameterBox around(const Vec3& nominal, double fraction) {
    ParameterBox b;
    for (int i = 0; i < 3; ++i) {
      const double half = fraction * (nominal[i] < 0 ? -nominal[i] : nominal[i]);
      b.lower[i] = nominal[i] - half;
      b.upper[i] = nominal[i] + half;
    }
    return b;
  }
  Vec3 width() const { return {upper[0] - lower[0], upper[1] - lower[1], upper[2] - lower[2]}; }
  Vec3 magnitude_bound() const {
    Vec3 m;
    for (int i = 0; i < 3; ++i) m[i] = std::max(upper[i] < 0 ? -upper[i] : upper[i],
                                                lower[i] < 0 ? -lower[i] : lower[i]);
    return m;
  }
};

// theta <- Proj(theta + dt * gamma .* tau), component-wise.
inline void projected_step(Vec3& theta, const Vec3& gamma, const Vec3& tau, double dt,
                           const ParameterBox& box) {
  for (int i = 0; i < 3; ++i) {
    const double rate = gamma[i] * tau[i];
    if (!(rate == rate)) continue;  // NaN: never let it into the estimate
    const bool blocked = (theta[i] >= box.upper[i] && rate > 0.0) ||
                         (theta[i] <= box.lower[i] && rate < 0.0);
    if (blocked) continue;
    theta[i] = std::clamp(theta[i] + dt * rate, box.lower[i], box.upper[i]);
  }
}

}  // namespace ehs::control
