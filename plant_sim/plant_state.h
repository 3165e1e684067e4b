#pragma once
// State of the true plant (model doc section 1): the 4 states of eq. (1)-(2)
// plus the servo-valve spool of the 2nd-order lag, in SI units except the
// spool, which is expressed as the equivalent current (xv = psi * spool).

namespace ehs::plant {

struct PlantState {
  double x1 = 0.0;                   // piston position from mid-stroke, m (+ = extending)
  double x2 = 0.0;                   // piston velocity, m/s
  double p1 = 0.0;                   // cap-side chamber pressure, Pa
  double p2 = 0.0;                   // rod-side chamber pressure, Pa
  double spool_ma = 0.0;             // effective spool opening, mA equivalent
  double spool_rate_ma_per_s = 0.0;  // its rate, mA/s (0 when the valve lag is off)
};

// Time derivative of every PlantState field, same order and units per second.
struct PlantDerivative {
  double x1 = 0.0;          // m/s
  double x2 = 0.0;          // m/s^2
  double p1 = 0.0;          // Pa/s
  double p2 = 0.0;          // Pa/s
  double spool_ma = 0.0;    // mA/s
  double spool_rate = 0.0;  // mA/s^2
};

}  // namespace ehs::plant
