#pragma once
// Discrete disturbance estimator (DDE, model doc section 3):
//   dhat(k+1) = xd''(k) - xb3(k),  dhat(0) = 0
// Since x2' = xb3 + d and x1 tracks xd, xd'' stands in for the unmeasured
// acceleration; the estimate lags the true d by one sample.

namespace ehs::control {

class DisturbanceEstimator {
 public:
  // The estimate to use at the current sample (computed at the previous one).
  double estimate() const { return dhat_; }

  // Records this sample's xd'' and xb3 for the next estimate.
  void advance(double xd2, double xb3) { dhat_ = xd2 - xb3; }

  void reset(double dhat = 0.0) { dhat_ = dhat; }

 private:
  double dhat_ = 0.0;
};

}  // namespace ehs::control
