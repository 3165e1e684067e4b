// The reduced form (4) used by the controller equals the full state equations
// (1)-(3) of the plant for random states and inputs (model doc section 5).

#include <random>

#include <gtest/gtest.h>

#include "controller/model_coefficients.h"
#include "plant_sim/cylinder_model.h"
#include "plant_sim/plant_parameters.h"

namespace ehs::control {
namespace {

TEST(ReducedModel, MatchesFullStateEquationsForRandomStatesAndInputs) {
  config::PlantParams cfg;
  cfg.mutable_valve()->set_enabled(false);  // xv = u, as the reduced form assumes
  const auto plant = plant::PlantParameters::from_config(cfg);
  const auto model = ModelCoefficients::from(cfg);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-0.2, 0.2), vel(-0.5, 0.5), pr(0.2e6, 9.8e6),
      cur(-10.0, 10.0);
  for (int i = 0; i < 10000; ++i) {
    plant::PlantState s{};
    s.x1 = pos(rng);
    s.x2 = vel(rng);
    s.p1 = pr(rng);
    s.p2 = pr(rng);
    const double u = cur(rng);
    const auto d = plant::derivatives(plant, s, u, 0.0);
    const double lhs = plant::reduced_g_xb3_rate(plant, s, d);

    const Regressors r = regressors(model, s.x1, s.x2, s.p1, s.p2, u >= 0.0);
    const double rhs = dot(model.ah1, r.h1bar) * u + dot(model.ah2, r.h2bar);
    const double g = dot(model.ag, r.gbar);
    EXPECT_NEAR(g, plant::reduced_g(plant, s.x1), 1e-12 * g);
    EXPECT_NEAR(lhs, rhs, 1e-9 * (std::abs(lhs) + std::abs(rhs)) + 1e-18) << "sample " << i;
  }
}

TEST(ReducedModel, CoefficientsHaveTheDocumentedValues) {
  const auto c = ModelCoefficients::from(config::PlantParams());
  EXPECT_NEAR(c.area_1, 5.0265e-3, 1e-7);
  EXPECT_NEAR(c.area_2, 3.4361e-3, 1e-7);
  EXPECT_NEAR(c.ag[0], 1.3e-3 * 8.89e-4, 1e-15);
  EXPECT_GT(c.ag[0] + c.ag[1] * 0.25 - c.area_1 * c.area_2 * 0.0625, 0.0);  // g(x) > 0 at the ends
  // a2 = V02 A1 - V01 A2 is a near-cancellation (model doc section 4).
  EXPECT_LT(std::abs(c.ag[1]), 0.1 * 8.89e-4 * c.area_1);
}

}  // namespace
}  // namespace ehs::control
