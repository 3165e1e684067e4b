// Step-halving study of the plant's RK4 sub-step h: for each h, run the same
// 2 s open-loop input at h and at h/2 and print the largest difference of
// the sampled (1 kHz) states. The default sub-step in idl/ehs_config.proto is
// the largest h whose differences are below the convergence bounds below
// (docs/plant-model.md has the table and the command).
//
// Usage: plant_step_halving

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "common/math_constants.h"
#include "idl/ehs_config.pb.h"
#include "plant_sim/hydraulic_plant.h"

namespace {

constexpr double kSampleTime = 1e-3;     // the control period, s
constexpr double kDuration = 2.0;        // s
constexpr double kPositionBound = 1e-9;  // m: "converged" (docs/plant-model.md)
constexpr double kPressureBound = 5.0;   // Pa

struct Case {
  std::string name;
  bool valve_lag;
  std::function<double(int, double)> u;  // u(k, t) in mA
  ehs::config::LoadProfile load;
};

struct Diff {
  double x1 = 0, x2 = 0, p = 0;
};

std::vector<ehs::plant::PlantState> run(const Case& c, double h) {
  ehs::config::PlantParams params;
  params.set_integration_substep_s(h);
  params.mutable_valve()->set_enabled(c.valve_lag);
  ehs::plant::HydraulicPlant plant(params, c.load);
  const int n = static_cast<int>(std::lround(kDuration / kSampleTime));
  std::vector<ehs::plant::PlantState> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  out.push_back(plant.state());
  for (int k = 0; k < n; ++k) {
    plant.step(c.u(k, k * kSampleTime), kSampleTime);
    out.push_back(plant.state());
  }
  return out;
}

Diff compare(const std::vector<ehs::plant::PlantState>& a,
             const std::vector<ehs::plant::PlantState>& b) {
  Diff d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d.x1 = std::max(d.x1, std::fabs(a[i].x1 - b[i].x1));
    d.x2 = std::max(d.x2, std::fabs(a[i].x2 - b[i].x2));
    d.p = std::max({d.p, std::fabs(a[i].p1 - b[i].p1), std::fabs(a[i].p2 - b[i].p2)});
  }
  return d;
}

}  // namespace

int main() {
  std::vector<Case> cases;
  cases.push_back({"valve steps +-5 mA, lag on", true,
                   [](int, double t) { return t < 1.0 ? 5.0 : -5.0; }, {}});
  cases.push_back({"valve steps +-5 mA, lag off", false,
                   [](int, double t) { return t < 1.0 ? 5.0 : -5.0; }, {}});
  ehs::config::LoadProfile sine_load;
  auto* st = sine_load.add_step();
  st->set_time_s(1.0);
  st->set_force_n(2000.0);
  auto* sn = sine_load.add_sine();
  sn->set_amplitude_n(1000.0);
  sn->set_frequency_hz(5.0);
  cases.push_back({"u = 3 sin(2 pi 2 t) mA, load 1 kN sine + 2 kN step", true,
                   [](int, double t) { return 3.0 * std::sin(ehs::kTwoPi * 2.0 * t); }, sine_load});
  // A controller fed by noisy sensors: a smooth command plus a new random
  // jitter every sample, which keeps exciting the hydraulic mode.
  std::vector<double> jitter;
  std::mt19937_64 jitter_rng(2);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 2000; ++i) jitter.push_back(0.3 * normal(jitter_rng));
  const auto jittered = [jitter](int k, double t) {
    return 3.0 * std::sin(ehs::kTwoPi * 2.0 * t) + jitter[static_cast<std::size_t>(k)];
  };
  cases.push_back({"u = 3 sin(2 pi 2 t) + N(0, 0.3^2) mA per sample, lag on", true, jittered, {}});
  cases.push_back({"u = 3 sin(2 pi 2 t) + N(0, 0.3^2) mA per sample, lag off", false, jittered, {}});
  // Full-current reversals, a new random sign every 10 ms.
  std::vector<double> signs;
  std::mt19937_64 rng(1);
  for (int i = 0; i < 200; ++i) signs.push_back(rng() % 2 ? 10.0 : -10.0);
  cases.push_back({"random bang-bang +-10 mA every 10 ms, lag on", true,
                   [signs](int k, double) { return signs[static_cast<std::size_t>(k / 10)]; },
                   {}});

  // Sub-steps that divide the 1 ms period (1 ms / n).
  const int divisions[] = {2, 4, 5, 8, 10, 12, 15, 16, 20, 25, 40, 50, 100};
  for (const Case& c : cases) {
    std::printf("\n%s (2 s, T = 1 ms; max over the 1 kHz samples of |run(h) - run(h/2)|)\n\n",
                c.name.c_str());
    std::printf("| h (us) | max dx1 (m) | max dx2 (m/s) | max dp (Pa) | converged |\n");
    std::printf("|---:|---:|---:|---:|:---:|\n");
    for (int n : divisions) {
      const double h = kSampleTime / n;
      const double us = h * 1e6;
      const Diff d = compare(run(c, h), run(c, 0.5 * h));
      const bool ok = d.x1 < kPositionBound && d.p < kPressureBound;
      std::printf("| %.4g | %.2e | %.2e | %.2e | %s |\n", us, d.x1, d.x2, d.p, ok ? "yes" : "no");
    }
  }
  return 0;
}
