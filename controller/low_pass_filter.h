#pragma once
// First-order low-pass filter, discretised exactly for a held input:
//   y(k) = alpha y(k-1) + (1 - alpha) x(k),  alpha = exp(-wc T)
// (model doc section 3, "the pressure low-pass discretised as a first-order
// filter with alpha = exp(-2 pi 10 T)"). The first sample initialises y.

#include <cmath>

namespace ehs::control {

class LowPassFilter {
 public:
  LowPassFilter() = default;
  LowPassFilter(double corner_rad_s, double sample_time_s)
      : alpha_(std::exp(-corner_rad_s * sample_time_s)) {}

  double update(double x) {
    if (!primed_) {
      y_ = x;
      primed_ = true;
    } else {
      y_ = alpha_ * y_ + (1.0 - alpha_) * x;
    }
    return y_;
  }
  double value() const { return y_; }
  void reset() { primed_ = false; y_ = 0.0; }
  // Start from a known output (e.g. 0 for a filtered derivative).
  void preload(double y) { y_ = y; primed_ = true; }

 private:
  double alpha_ = 0.0;
  double y_ = 0.0;
  bool primed_ = false;
};

}  // namespace ehs::control
