#pragma once
// Desired trajectories with derivatives up to the third (xd must be C3 for the
// backstepping design, model doc section 3):
//   sine:            xd = x0 + A sin(2 pi f t + phi)   (the paper's 50 sin(0.2 pi t) mm)
//   point to point:  xd = x_a + (x_b - x_a) s(tau), tau = (t - t0)/Tm in [0, 1],
//                    s = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 (7th order: zero
//                    velocity, acceleration and jerk at both ends)
//   multi-sine:      sum of sines
// Pure function of time: the same object serves ehs-sim and the controller process.

#include <vector>

#include "controller/reference_sample.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

class ReferenceGenerator {
 public:
  explicit ReferenceGenerator(const config::Reference& ref);

  ReferenceSample at(double t) const;

  // Frequency of the dominant sine (Hz), 0 when the reference is not a sine.
  // Used for the phase-lag metric phi.
  double fundamental_hz() const { return fundamental_hz_; }

 private:
  struct Sine {
    double amplitude, omega, phase, offset;
  };
  enum class Kind { kSines, kPointToPoint };

  Kind kind_ = Kind::kSines;
  std::vector<Sine> sines_;
  config::PointToPointReference move_;
  double fundamental_hz_ = 0.0;
};

}  // namespace ehs::control
