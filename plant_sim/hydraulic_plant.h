#pragma once
// The true electro-hydraulic plant (model doc section 1): cylinder, servo
// valve with its lag, friction and load, integrated with classical RK4 in
// fixed sub-steps under a zero-order hold of the valve current u.
//
//   step(u, dt): n = ceil(dt/h) sub-steps of h = effective_substep_s(), the
//   last one shortened so they sum to exactly dt (the interval is first split
//   at any load step inside it, so no sub-step straddles a jump of fL); after
//   each sub-step the
//   pressures are clamped to [Pr, Ps] and the position to +-stroke/2, with a
//   velocity into the stop set to 0 (inelastic stop). cylinder_model.h holds
//   the derivative and how it behaves at those limits.
//
// Inputs: u (mA), dt (s). Outputs: state(), time(), load_force_n(), true_xb3().
// Time is an argument: the plant's clock advances only through step().

#include "idl/ehs_config.pb.h"
#include "plant_sim/load_force.h"
#include "plant_sim/plant_parameters.h"
#include "plant_sim/plant_state.h"

namespace ehs::plant {

class HydraulicPlant {
 public:
  // Throws std::invalid_argument on parameters that describe no cylinder
  // (PlantParameters::from_config).
  HydraulicPlant(const config::PlantParams& params, const config::LoadProfile& load);

  // Back to the initial condition at t = 0.
  void reset();

  // Advances by dt_s (> 0) holding applied_current_ma(u_ma) constant.
  void step(double u_ma, double dt_s);

  // The current the valve coil actually carries for a requested u: clamped to
  // +-rated_current_ma, and 0 (null) for a non-finite request. Defence in
  // depth: whoever sent u, the cylinder sees no more than the real valve gives.
  double applied_current_ma(double u_ma) const;

  const PlantState& state() const { return state_; }
  double time() const { return t_; }

  // fL at the current time, N (positive opposes extension).
  double load_force_n() const { return load_.at(t_); }

  // (A1*p1 - A2*p2)/m of the true plant, m/s^2 (telemetry; eq. 4).
  double true_xb3() const;

  const PlantParameters& parameters() const { return params_; }

  // The sub-step actually used: the configured one, or less when friction
  // makes the ODE stiffer than RK4 can follow at that step (friction.h).
  double effective_substep_s() const { return h_; }

 private:
  // Sub-steps over [t0, t0 + span], an interval free of load steps.
  void integrate(double u_ma, double t0, double span);
  // integrate() for kLag == params_.valve_lag, kSines == load_.has_sines().
  template <bool kLag, bool kSines>
  void integrate_span(double u_ma, double t0, double span);
  void advance_clock(double dt_s);

  PlantParameters params_;
  LoadForce load_;
  double h_;
  PlantState state_;
  double t_ = 0.0;
  double t_compensation_ = 0.0;  // Kahan remainder of t_
};

}  // namespace ehs::plant
