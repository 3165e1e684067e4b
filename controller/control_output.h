#pragma once
// What one update of a control law produces: the valve current request and
// the law's internals for telemetry (z1..z3, dhat, estimates, k3).

#include <array>

namespace ehs::control {

struct ControlTelemetry {
  double z1 = 0.0;     // tracking error x1 - xd, m
  double z2 = 0.0;     // velocity error x2 - x2d, m/s
  double z3 = 0.0;     // acceleration error xb3 - xb3d, m/s^2
  double dhat = 0.0;   // disturbance estimate, m/s^2 (d = -fL/m)
  double k3 = 0.0;     // robust gain eta3 + h(x, u)
  double xb3dot_hat = 0.0;  // observer estimate of d(xb3)/dt, m/s^3
  // Parameter estimates [a1 a2 1 | a3 a4 a5 | a6 a7 a8] (model doc eq. 4).
  std::array<double, 9> theta{};
};

struct ControlOutput {
  double u_ma = 0.0;              // requested valve current, mA (already within the law's limit)
  double u_unsaturated_ma = 0.0;  // before the law's own saturation
  ControlTelemetry telemetry;
};

}  // namespace ehs::control
