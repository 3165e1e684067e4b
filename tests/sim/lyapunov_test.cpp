// With exact parameters and no disturbance, V = V2 + V3 = z1^2/2 + z2^2/2 +
// g(x) z3^2/2 decreases along closed-loop trajectories after the initial
// transient (model doc section 5). Regulation from a 3 mm offset, noise-free.

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "controller/model_coefficients.h"
#include "sim/closed_loop.h"

namespace ehs::sim {
namespace {

double lyapunov(const LoopSample& x, const control::ModelCoefficients& c) {
  const auto& t = x.control.telemetry;
  const control::Regressors r = control::regressors(c, x.truth.x1, 0, 0, 0, true);
  return 0.5 * t.z1 * t.z1 + 0.5 * t.z2 * t.z2 + 0.5 * control::dot(c.ag, r.gbar) * t.z3 * t.z3;
}

TEST(Lyapunov, DecreasesAfterTheInitialTransient) {
  config::Scenario s;
  s.set_duration_s(1.0);
  auto* hold = s.mutable_reference()->mutable_point_to_point();  // xd = 0 throughout
  hold->set_start_m(0.0);
  hold->set_end_m(0.0);
  s.mutable_plant()->set_initial_position_m(-0.003);
  const auto c = control::ModelCoefficients::from(s.controller().nominal_model());
  for (const char* law : {"drc", "narc"}) {
    std::vector<double> v;
    RunOptions o;
    o.on_sample = [&](const LoopSample& x) { v.push_back(lyapunov(x, c)); };
    run_closed_loop(s, law, o);
    ASSERT_EQ(v.size(), 1000u);
    // The sampled loop with the valve lag and the 10 Hz pressure filter rings
    // at the hydraulic mode, so V is checked on its envelope: the maximum over
    // each 50 ms window falls from one window to the next once the first
    // window (saturated start) is over, and ends five decades down.
    std::vector<double> envelope;
    for (std::size_t w = 0; w < v.size() / 50; ++w) {
      envelope.push_back(*std::max_element(v.begin() + 50 * w, v.begin() + 50 * (w + 1)));
    }
    for (std::size_t i = 2; i < envelope.size(); ++i) {
      EXPECT_LT(envelope[i], envelope[i - 1]) << law << " window " << i;
    }
    EXPECT_LT(envelope.back(), 1e-5 * envelope[1]) << law;
  }
}

}  // namespace
}  // namespace ehs::sim
