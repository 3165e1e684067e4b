#pragma once
// Robust gain k3 = eta3 + h(x, u) of the NARC/DRC step 3 (model doc section 3):
//
//   h = |agM|^2 |phi_g|^2/(4 eps_g) + |ah1M|^2 |h1bar u|^2/(4 eps_h1)
//     + |ah2M|^2 |h2bar|^2/(4 eps_h2) + (k1+k2)^2 H1^2 |ag_max|^2 |gbar|^2/(4 eps_d)
//     + H2^2 |ag_max|^2 |gbar|^2/(4 eps_e)
//
// with aM = a_max - a_min. The paper's Euclidean norms mix units (the regressor
// components have different dimensions) and inflate h by up to 15 orders of
// magnitude, so by default each |aM| |phi| is the component-wise bound
// sum_i |aM_i| |phi_i| (docs/control-design.md). u is the previous sample's
// applied current: h grows with u^2, so using the current u would be positive
// feedback on u.

#include "controller/model_coefficients.h"
#include "controller/parameter_projection.h"

namespace ehs::control {

struct RobustGainParams {
  double eta3 = 0.0;
  double eps_g = 1.0, eps_h1 = 1.0, eps_h2 = 1.0, eps_d = 1.0, eps_e = 1.0;
  double k1_plus_k2 = 0.0;  // k1 + k2
  double h1 = 0.0;          // H1, bound on |d - dhat|
  double h2 = 0.0;          // H2, bound on the observer error
  bool euclidean = false;   // the paper's literal norms (for the `paper` preset)
};

struct ParameterBoxes {
  ParameterBox g, h1, h2;
};

// Returns k3 = eta3 + h.
double robust_gain(const RobustGainParams& p, const ParameterBoxes& boxes, const Regressors& r,
                   const Vec3& phi_g, double u_prev_ma);

}  // namespace ehs::control
