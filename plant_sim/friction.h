#pragma once
// Friction force on the piston, opposing its velocity v (config Friction):
//
//   F = b*v + Fc*tanh(v / v_s)
//
// v_s smooths the sign of v so the ODE stays Lipschitz; the price is a stiff
// mode of rate (b + Fc/v_s)/m near v = 0, which bounds the integrator sub-step
// (HydraulicPlant::effective_substep_s).

#include <cmath>

#include "idl/ehs_config.pb.h"

namespace ehs::plant {

struct FrictionModel {
  double viscous_n_s_per_m = 0.0;  // b
  double coulomb_n = 0.0;          // Fc
  double inv_smoothing = 0.0;      // 1/v_s, s/m

  static FrictionModel from_config(const config::Friction& cfg) {
    return {cfg.viscous_n_s_per_m(), cfg.coulomb_n(), 1.0 / cfg.coulomb_smoothing_m_per_s()};
  }

  bool enabled() const { return viscous_n_s_per_m > 0.0 || coulomb_n > 0.0; }

  // dF/dv at v = 0, the largest slope of F: the stiffness the integrator sees.
  double max_slope() const { return viscous_n_s_per_m + coulomb_n * inv_smoothing; }

  double force(double v) const {
    // tanh only when it matters: it is the costliest call in the derivative.
    const double coulomb = coulomb_n > 0.0 ? coulomb_n * std::tanh(v * inv_smoothing) : 0.0;
    return viscous_n_s_per_m * v + coulomb;
  }
};

}  // namespace ehs::plant
