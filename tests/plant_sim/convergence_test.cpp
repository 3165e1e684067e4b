// Step halving at the default sub-step (idl/ehs_config.proto): halving h
// changes the sampled trajectory by less than 5 % of the standard sensor noise
// (sigma 1 um and 50 kPa, model doc section 4): 5e-8 m and 2.5 kPa, and the
// differences shrink like h^4 (RK4 keeps its order through the spool zero
// crossings and load steps). docs/plant-model.md has the full table from
// plant_step_halving.

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "plant_sim/hydraulic_plant.h"

namespace ehs::plant {
namespace {

constexpr double kT = 1e-3;
constexpr double kPi = 3.141592653589793;
// 5 % of the standard sensor noise sigma of each channel.
constexpr double kPositionBound = 0.05 * 1e-6;  // m
constexpr double kPressureBound = 0.05 * 50e3;  // Pa

struct Difference {
  double x1 = 0.0;
  double p = 0.0;
};

using Input = std::function<double(double)>;

std::vector<PlantState> trajectory(double h, const Input& u, const config::LoadProfile& load,
                                   double duration) {
  config::PlantParams cfg;
  cfg.set_integration_substep_s(h);
  HydraulicPlant plant(cfg, load);
  std::vector<PlantState> out;
  const int n = static_cast<int>(std::lround(duration / kT));
  for (int k = 0; k < n; ++k) {
    plant.step(u(k * kT), kT);
    out.push_back(plant.state());
  }
  return out;
}

Difference halving_difference(double h, const Input& u, const config::LoadProfile& load,
                              double duration = 2.0) {
  const auto a = trajectory(h, u, load, duration);
  const auto b = trajectory(0.5 * h, u, load, duration);
  Difference d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d.x1 = std::max(d.x1, std::fabs(a[i].x1 - b[i].x1));
    d.p = std::max({d.p, std::fabs(a[i].p1 - b[i].p1), std::fabs(a[i].p2 - b[i].p2)});
  }
  return d;
}

double valve_steps(double t) { return t < 1.0 ? 5.0 : -5.0; }
double sine_drive(double t) { return 3.0 * std::sin(2.0 * kPi * 2.0 * t); }

config::LoadProfile step_and_sine_load() {
  config::LoadProfile load;
  auto* step = load.add_step();
  step->set_time_s(1.0);
  step->set_force_n(2000.0);
  auto* sine = load.add_sine();
  sine->set_amplitude_n(1000.0);
  sine->set_frequency_hz(5.0);
  return load;
}

const double kDefaultSubstep = config::PlantParams().integration_substep_s();

TEST(Convergence, ValveStepsAreConvergedAtTheDefaultSubstep) {
  const Difference d = halving_difference(kDefaultSubstep, valve_steps, {});
  EXPECT_LT(d.x1, kPositionBound);
  EXPECT_LT(d.p, kPressureBound);
}

TEST(Convergence, SineDriveWithLoadStepAndSineIsConvergedAtTheDefaultSubstep) {
  const Difference d = halving_difference(kDefaultSubstep, sine_drive, step_and_sine_load());
  EXPECT_LT(d.x1, kPositionBound);
  EXPECT_LT(d.p, kPressureBound);
}

TEST(Convergence, ACoarseSubstepIsDetectablyNotConverged) {
  // The same criterion rejects 500 us, so the checks above can fail.
  const Difference d = halving_difference(500e-6, valve_steps, {});
  EXPECT_GT(d.x1, kPositionBound);
  EXPECT_GT(d.p, kPressureBound);
}

TEST(Convergence, DifferencesShrinkLikeTheFourthPowerOfTheSubstep) {
  // Spool zero crossings (at t = 1 s) and the load step would cut this to ~4
  // (second order) or ~2 (first order) if RK4 integrated across them.
  for (const auto& [u, load] : {std::pair<Input, config::LoadProfile>{valve_steps, {}},
                                {sine_drive, step_and_sine_load()}}) {
    const Difference fine = halving_difference(kDefaultSubstep, u, load);
    const Difference coarse = halving_difference(2.0 * kDefaultSubstep, u, load);
    EXPECT_GT(coarse.x1 / fine.x1, 10.0);
    EXPECT_GT(coarse.p / fine.p, 10.0);
  }
}

}  // namespace
}  // namespace ehs::plant
