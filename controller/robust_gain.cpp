#include "controller/robust_gain.h"

#include <cmath>

namespace ehs::control {
namespace {

// Bound on |a . phi| for a in a box of per-component magnitudes `a`.
double weighted(const Vec3& a, const Vec3& phi, bool euclidean) {
  if (euclidean) {
    return std::sqrt(dot(a, a)) * std::sqrt(dot(phi, phi));
  }
  return std::fabs(a[0]) * std::fabs(phi[0]) + std::fabs(a[1]) * std::fabs(phi[1]) +
         std::fabs(a[2]) * std::fabs(phi[2]);
}

}  // namespace

double robust_gain(const RobustGainParams& p, const ParameterBoxes& boxes, const Regressors& r,
                   const Vec3& phi_g, double u_prev_ma) {
  const Vec3 h1u = {r.h1bar[0] * u_prev_ma, r.h1bar[1] * u_prev_ma, r.h1bar[2] * u_prev_ma};
  const double tg = weighted(boxes.g.width(), phi_g, p.euclidean);
  const double th1 = weighted(boxes.h1.width(), h1u, p.euclidean);
  const double th2 = weighted(boxes.h2.width(), r.h2bar, p.euclidean);
  const double gmax = weighted(boxes.g.magnitude_bound(), r.gbar, p.euclidean);
  const double h = tg * tg / (4.0 * p.eps_g) + th1 * th1 / (4.0 * p.eps_h1) +
                   th2 * th2 / (4.0 * p.eps_h2) +
                   p.k1_plus_k2 * p.k1_plus_k2 * p.h1 * p.h1 * gmax * gmax / (4.0 * p.eps_d) +
                   p.h2 * p.h2 * gmax * gmax / (4.0 * p.eps_e);
  return p.eta3 + h;
}

}  // namespace ehs::control
