#include "plant_sim/load_force.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/math_constants.h"

namespace ehs::plant {
LoadForce::LoadForce(const config::LoadProfile& profile) : constant_n_(profile.constant_n()) {
  steps_.reserve(static_cast<std::size_t>(profile.step_size()));
  for (const auto& s : profile.step()) steps_.push_back({s.time_s(), s.force_n()});
  // Stable, so steps at the same time keep their order (their sum is the same anyway).
  std::stable_sort(steps_.begin(), steps_.end(),
                   [](const Step& a, const Step& b) { return a.time_s < b.time_s; });
  sines_.reserve(static_cast<std::size_t>(profile.sine_size()));
  for (const auto& s : profile.sine()) {
    sines_.push_back({s.amplitude_n(), kTwoPi * s.frequency_hz(), s.phase_rad()});
  }
}

double LoadForce::steps_at(double t) const {
  double f = constant_n_;
  for (const Step& s : steps_) {
    if (t < s.time_s) break;
    f += s.force_n;
  }
  return f;
}

double LoadForce::smooth_at(double t) const {
  double f = 0.0;
  for (const Sine& s : sines_) f += s.amplitude_n * std::sin(s.omega_rad_s * t + s.phase_rad);
  return f;
}

double LoadForce::next_step_after(double t) const {
  for (const Step& s : steps_) {
    if (s.time_s > t) return s.time_s;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace ehs::plant
