#include "plant_sim/plant_parameters.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/math_constants.h"

namespace ehs::plant {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

PlantParameters PlantParameters::from_config(const config::PlantParams& cfg) {
  PlantParameters p;
  p.ps = cfg.supply_pressure_pa();
  p.pr = cfg.return_pressure_pa();
  p.a1 = 0.25 * kPi * cfg.bore_diameter_m() * cfg.bore_diameter_m();
  p.a2 = p.a1 - 0.25 * kPi * cfg.rod_diameter_m() * cfg.rod_diameter_m();
  p.ka = p.a2 / p.a1;
  p.mass = cfg.load_mass_kg();
  p.inv_mass = 1.0 / p.mass;
  p.beta_e = cfg.bulk_modulus_pa();
  p.ct = cfg.leakage_m3_per_s_pa();
  p.g = cfg.valve_flow_gain();
  p.v01 = cfg.chamber_volume_1_m3();
  p.v02 = cfg.chamber_volume_2_m3();
  p.x_max = 0.5 * cfg.stroke_m();
  p.valve_lag = cfg.valve().enabled();
  const double wn = kTwoPi * cfg.valve().natural_frequency_hz();
  p.wn2 = wn * wn;
  p.two_zeta_wn = 2.0 * cfg.valve().damping() * wn;
  p.friction = FrictionModel::from_config(cfg.friction());
  p.substep_s = cfg.integration_substep_s();
  p.rated_current_ma = cfg.valve_rated_current_ma();

  if (!(p.a2 > 0.0)) {
    throw std::invalid_argument("plant.rod_diameter_m " + fmt(cfg.rod_diameter_m()) +
                                " leaves no annulus area with bore_diameter_m " +
                                fmt(cfg.bore_diameter_m()));
  }
  if (!(p.ps > p.pr)) {
    throw std::invalid_argument("plant.supply_pressure_pa " + fmt(p.ps) +
                                " must exceed return_pressure_pa " + fmt(p.pr));
  }
  // The chambers must keep a positive volume at the end stops, or eq. (2) divides by zero.
  if (!(p.v01 - p.a1 * p.x_max > 0.0)) {
    throw std::invalid_argument("plant.chamber_volume_1_m3 " + fmt(p.v01) +
                                " is not larger than A1*stroke/2 = " + fmt(p.a1 * p.x_max) +
                                " m^3: chamber 1 would vanish at the retracted stop");
  }
  if (!(p.v02 - p.a2 * p.x_max > 0.0)) {
    throw std::invalid_argument("plant.chamber_volume_2_m3 " + fmt(p.v02) +
                                " is not larger than A2*stroke/2 = " + fmt(p.a2 * p.x_max) +
                                " m^3: chamber 2 would vanish at the extended stop");
  }
  if (std::fabs(cfg.initial_position_m()) > p.x_max) {
    throw std::invalid_argument("plant.initial_position_m " + fmt(cfg.initial_position_m()) +
                                " is outside the stroke (+-" + fmt(p.x_max) + " m)");
  }

  const double p2_0 = (p.ka * p.ka * p.ps + p.pr) / (1.0 + p.ka * p.ka * p.ka);
  p.initial.x1 = cfg.initial_position_m();
  p.initial.x2 = 0.0;
  p.initial.p2 = std::clamp(p2_0, p.pr, p.ps);
  p.initial.p1 = std::clamp(p.ka * p2_0, p.pr, p.ps);
  p.initial.spool_ma = 0.0;
  p.initial.spool_rate_ma_per_s = 0.0;
  return p;
}

}  // namespace ehs::plant
