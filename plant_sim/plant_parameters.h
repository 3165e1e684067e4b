#pragma once
// The plant's constants in SI units, derived once from config::PlantParams so
// the state derivative (cylinder_model.h) does no repeated arithmetic on them.
//
//   A1 = pi/4 * bore^2,  A2 = A1 - pi/4 * rod^2,  kA = A2/A1   (model doc section 2)
//   V1 = V01 + A1*x1,    V2 = V02 - A2*x1                      (eq. 2)
//
// Initial condition (model doc "Conventions"): at rest at initial_position_m,
// with the steady extending pressure split at zero net force (A1*P1 = A2*P2):
//
//   P2(0) = (kA^2*Ps + Pr) / (1 + kA^3),  P1(0) = kA*P2(0)
//
// which for Pr = 0 is the document's P2(0) = Ps/(kA + 1/kA^2).

#include "idl/ehs_config.pb.h"
#include "plant_sim/friction.h"
#include "plant_sim/plant_state.h"

namespace ehs::plant {

struct PlantParameters {
  double ps = 0.0;            // supply pressure, Pa
  double pr = 0.0;            // return pressure, Pa
  double a1 = 0.0;            // cap-side piston area, m^2
  double a2 = 0.0;            // rod-side annulus area, m^2
  double ka = 0.0;            // A2/A1
  double mass = 0.0;          // kg
  double inv_mass = 0.0;      // 1/kg
  double beta_e = 0.0;        // effective bulk modulus, Pa
  double ct = 0.0;            // internal leakage, m^3/(s Pa)
  double g = 0.0;             // valve flow gain kq*psi, m^3/(s mA sqrt(Pa))
  double v01 = 0.0;           // chamber 1 volume at mid-stroke, m^3
  double v02 = 0.0;           // chamber 2 volume at mid-stroke, m^3
  double x_max = 0.0;         // end stops at +-stroke/2, m
  bool valve_lag = true;      // 2nd-order spool lag on (else spool = u)
  double wn2 = 0.0;           // valve wn^2, 1/s^2
  double two_zeta_wn = 0.0;   // valve 2*zeta*wn, 1/s
  double rated_current_ma = 0.0;  // the valve opens no further than +-this, mA
  FrictionModel friction;
  double substep_s = 0.0;     // configured RK4 sub-step, s
  PlantState initial;         // initial condition (see above)

  // Throws std::invalid_argument naming the field if the parameters cannot
  // describe a cylinder (a chamber volume not positive over the stroke, the
  // initial position outside it). Range checks are config_loader's job.
  static PlantParameters from_config(const config::PlantParams& cfg);
};

}  // namespace ehs::plant
