#include "controller/model_coefficients.h"

#include <algorithm>
#include <cmath>

#include "common/math_constants.h"

namespace ehs::control {

ModelCoefficients ModelCoefficients::from(const config::PlantParams& p) {
  ModelCoefficients c;
  const double bore = p.bore_diameter_m();
  const double rod = p.rod_diameter_m();
  c.area_1 = kPi / 4.0 * bore * bore;
  c.area_2 = c.area_1 - kPi / 4.0 * rod * rod;
  c.mass = p.load_mass_kg();
  c.supply_pa = p.supply_pressure_pa();
  c.return_pa = p.return_pressure_pa();
  c.area_ratio = c.area_2 / c.area_1;
  c.beta = c.area_1 * p.bulk_modulus_pa() / c.mass;

  const double v01 = p.chamber_volume_1_m3();
  const double v02 = p.chamber_volume_2_m3();
  const double g = p.valve_flow_gain();
  const double ct = p.leakage_m3_per_s_pa();
  const double a1 = c.area_1, a2 = c.area_2, ka = c.area_ratio, beta = c.beta;
  // Coefficients a1..a8 of eq. (4).
  c.ag = {v01 * v02, v02 * a1 - v01 * a2, 1.0};
  c.ah1 = {beta * v02 * g, beta * ka * v01 * g, beta * g * a2};
  c.ah2 = {ct * beta * (v02 + ka * v01), beta * (v02 * a1 + ka * v01 * a2),
           beta * a2 * (a1 - a2)};
  return c;
}

Regressors regressors(const ModelCoefficients& c, double x1, double x2, double p1, double p2,
                      bool valve_opening_positive) {
  const double ps = c.supply_pa, pr = c.return_pa;
  // The filtered pressures may sit slightly outside [Pr, Ps]; the roots must stay real.
  const auto root = [](double v) { return std::sqrt(std::max(v, 0.0)); };
  const double r1 = valve_opening_positive ? root(ps - p1) : root(p1 - pr);
  const double r2 = valve_opening_positive ? root(p2 - pr) : root(ps - p2);
  const double a1a2 = c.area_1 * c.area_2;
  Regressors r;
  r.gbar = {1.0, x1, -a1a2 * x1 * x1};
  r.gbar_dot = {0.0, x2, -2.0 * a1a2 * x1 * x2};
  r.h1bar = {r1, r2, (r2 - r1) * x1};
  r.h2bar = {p2 - p1, -x2, x1 * x2};
  return r;
}

}  // namespace ehs::control
