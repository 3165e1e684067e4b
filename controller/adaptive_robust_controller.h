#pragma once
// NARC (nonlinear adaptive robust control) and DRC (its deterministic robust
// twin, no adaptation) of Feng & Yan 2020, model doc section 3:
//
//   z1 = x1 - xd,  x2d = xd' - k1 z1,  z2 = x2 - x2d                  (step 1)
//   xb3d = xd'' - z1 - k1 z1' - k2 z2 - dhat,  k2 = H1^2/(4 delta) + eta2
//   z3 = xb3 - xb3d                                                    (step 2)
//   u  = (u1 + u2) / (ah1 . h1bar)                                     (step 3)
//   u1 = -ah2 . h2bar - (1/2)(ag . gbar') z3 + (ag . gbar) D
//   u2 = -z2 - k3 z3,   k3 = eta3 + h(x, u)
//   D  = (k1 + k1^2 k2) z1 - (1 + k1 k2) z2 + xb3dot_hat
//
// with dhat from the discrete disturbance estimator, xb3dot_hat from the
// sliding-mode observer, and (NARC) the adaptation with projection
//   ag'  = Proj(Tg z3 phi_g),  ah1' = Proj(Th1 z3 h1bar u),  ah2' = Proj(Th2 z3 h2bar),
//   phi_g = (1/2) gbar' z3 - gbar D,
// integrated with Euler at T using the applied (saturated) u. The signs make
// the cross terms of V_a cancel (derivation in docs/control-design.md).
// Inputs: filtered state (x1, x2, low-passed p1, p2), reference up to xd'''.
// Output: valve current (mA) and the internals for telemetry.

#include <string>

#include "controller/control_law.h"
#include "controller/disturbance_estimator.h"
#include "controller/model_coefficients.h"
#include "controller/parameter_projection.h"
#include "controller/robust_gain.h"
#include "controller/sliding_mode_observer.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

class AdaptiveRobustController final : public ControlLaw {
 public:
  enum class Variant { kDrc, kNarc };

  AdaptiveRobustController(Variant variant, const config::RobustGains& gains,
                           const config::PlantParams& nominal_model, double current_limit_ma,
                           double sample_time_s);

  void reset() override;
  ControlOutput update(const FilteredState& x, const ReferenceSample& ref, double dt_s) override;
  // Bumpless: the error at the switch, e0 + e1 (t - t0), is added to the
  // reference and blended out with a C3 smooth step over take_over_blend_s.
  void take_over(const FilteredState& x, const ReferenceSample& ref, double u_applied_ma) override;

  const ModelCoefficients& nominal() const { return nominal_; }
  const ParameterBoxes& boxes() const { return boxes_; }

 private:
  Variant variant_;
  ModelCoefficients nominal_;
  ParameterBoxes boxes_;
  RobustGainParams robust_;
  double k1_, k2_;
  Vec3 gamma_g_, gamma_h1_, gamma_h2_;
  double limit_ma_;

  // Internal state (reset() restores it).
  Vec3 ag_, ah1_, ah2_;
  DisturbanceEstimator dde_;
  SlidingModeObserver observer_;
  double u_prev_ = 0.0;

  // Take-over blend (inactive when blend_active_ is false).
  double blend_time_s_;
  bool blend_active_ = false;
  double blend_t0_ = 0.0, blend_e0_ = 0.0, blend_e1_ = 0.0;
  ReferenceSample blended(const ReferenceSample& ref, double t);
};

}  // namespace ehs::control
