#pragma once
// The controller's model of the cylinder in reduced form (model doc eq. 4):
//
//   g(x) xb3' = h1(x) u + h2(x),  xb3 = (A1 x3 - A2 x4)/m,  d = -fL/m
//   g(x)  = a1 + a2 x1 - A1 A2 x1^2            = ag . gbar
//   h1(x) = a3 R1 + a4 R2 + a5 (R2 - R1) x1    = ah1 . h1bar
//   h2(x) = a6 (x4 - x3) - a7 x2 + a8 x1 x2    = ah2 . h2bar
//
// Built once from the (nominal) plant parameters the controller believes.

#include <array>

#include "idl/ehs_config.pb.h"

namespace ehs::control {

using Vec3 = std::array<double, 3>;

struct ModelCoefficients {
  double area_1 = 0.0;        // A1, m^2
  double area_2 = 0.0;        // A2, m^2
  double mass = 0.0;          // m, kg
  double supply_pa = 0.0;     // Ps
  double return_pa = 0.0;     // Pr
  double beta = 0.0;          // A1 be / m
  double area_ratio = 0.0;    // kA = A2 / A1
  Vec3 ag{};                  // [a1 a2 1]
  Vec3 ah1{};                 // [a3 a4 a5]
  Vec3 ah2{};                 // [a6 a7 a8]

  static ModelCoefficients from(const config::PlantParams& p);

  // xb3 = (A1 p1 - A2 p2)/m, an acceleration (m/s^2).
  double xb3(double p1, double p2) const { return (area_1 * p1 - area_2 * p2) / mass; }
};

// Regressors of eq. (4). `valve_opening_positive` selects the branch of the
// valve index function s(u) in R1, R2 (eq. 3).
struct Regressors {
  Vec3 gbar{};      // [1, x1, -A1 A2 x1^2]
  Vec3 gbar_dot{};  // d(gbar)/dt = [0, x2, -2 A1 A2 x1 x2]
  Vec3 h1bar{};     // [R1, R2, (R2 - R1) x1]
  Vec3 h2bar{};     // [x4 - x3, -x2, x1 x2]
};

Regressors regressors(const ModelCoefficients& c, double x1, double x2, double p1, double p2,
                      bool valve_opening_positive);

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace ehs::control
