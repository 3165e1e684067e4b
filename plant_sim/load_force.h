#pragma once
// External load force fL(t) on the piston (config LoadProfile):
//
//   fL(t) = constant + sum_i F_i * [t >= t_i] + sum_j A_j * sin(2*pi*f_j*t + phi_j)
//
// A positive fL opposes extension (model doc "Conventions": d = -fL/m).

#include <vector>

#include "idl/ehs_config.pb.h"

namespace ehs::plant {

class LoadForce {
 public:
  explicit LoadForce(const config::LoadProfile& profile);

  // Load force at plant time t, N (a step counts from its time on).
  double at(double t) const { return steps_at(t) + smooth_at(t); }

  // The two parts of fL, for an integrator that must not straddle a step:
  // constant + the steps that have occurred by t (piecewise constant) ...
  double steps_at(double t) const;
  // ... and the sines (smooth).
  double smooth_at(double t) const;

  // The first step time strictly after t (+infinity when there is none):
  // where the integrator breaks a sub-step so RK4 never straddles the jump.
  double next_step_after(double t) const;

  bool has_sines() const { return !sines_.empty(); }

 private:
  struct Step {
    double time_s;
    double force_n;
  };
  struct Sine {
    double amplitude_n;
    double omega_rad_s;
    double phase_rad;
  };
  double constant_n_;
  std::vector<Step> steps_;  // sorted by time
  std::vector<Sine> sines_;
};

}  // namespace ehs::plant
