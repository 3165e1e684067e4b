#pragma once
// Desired motion at one instant: xd and its derivatives up to the third
// (the NARC design needs xd in C3, model doc section 3).

namespace ehs::control {

struct ReferenceSample {
  double xd = 0.0;   // m
  double xd1 = 0.0;  // m/s
  double xd2 = 0.0;  // m/s^2
  double xd3 = 0.0;  // m/s^3
};

}  // namespace ehs::control
