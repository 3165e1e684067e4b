// The state derivative of plant_sim/cylinder_model.h: eq. (1)-(4) of the model
// document and its behaviour at the physical limits.

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "plant_sim/cylinder_model.h"
#include "plant_sim/plant_parameters.h"

namespace ehs::plant {
namespace {

constexpr double kPi = 3.141592653589793;

PlantParameters nominal(bool lag = false) {
  config::PlantParams cfg;
  cfg.mutable_valve()->set_enabled(lag);
  return PlantParameters::from_config(cfg);
}

TEST(PlantParameters, DerivedConstantsMatchTheModelDocument) {
  const PlantParameters p = nominal();
  EXPECT_NEAR(p.a1, 5.0265e-3, 1e-7);
  EXPECT_NEAR(p.a2, 3.4361e-3, 1e-7);
  EXPECT_NEAR(p.ka, p.a2 / p.a1, 1e-15);
  EXPECT_DOUBLE_EQ(p.x_max, 0.25);
  // Initial split (model doc "Conventions"): P2 ~ 3.54 MPa, P1 = kA P2 ~ 2.42 MPa, zero net force.
  EXPECT_NEAR(p.initial.p2, p.ps / (p.ka + 1.0 / (p.ka * p.ka)), 1e-6);
  EXPECT_NEAR(p.initial.p2, 3.54e6, 0.01e6);
  EXPECT_NEAR(p.initial.p1, 2.42e6, 0.01e6);
  EXPECT_NEAR(p.a1 * p.initial.p1 - p.a2 * p.initial.p2, 0.0, 1e-8);
  EXPECT_EQ(p.initial.x2, 0.0);
  EXPECT_EQ(p.initial.spool_ma, 0.0);
}

TEST(PlantParameters, RejectsAChamberThatVanishesInsideTheStroke) {
  config::PlantParams cfg;
  cfg.set_chamber_volume_2_m3(8.0e-4);  // < A2 * 0.25 m = 8.59e-4 m^3
  try {
    PlantParameters::from_config(cfg);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chamber_volume_2_m3"), std::string::npos) << e.what();
  }
}

TEST(PlantParameters, RejectsAnInitialPositionOutsideTheStroke) {
  config::PlantParams cfg;
  cfg.set_initial_position_m(0.3);
  EXPECT_THROW(PlantParameters::from_config(cfg), std::invalid_argument);
}

// Model doc section 5: the reduced form (4) and the full equations give the
// same g(x)*xb3' for random states and inputs. h1, h2 are built here from the
// document's a1..a8, independently of the plant code.
TEST(CylinderModel, ReducedFormMatchesFullEquations) {
  const PlantParameters p = nominal();
  const double beta = p.a1 * p.beta_e / p.mass;
  const double a3 = beta * p.v02 * p.g;
  const double a4 = beta * p.ka * p.v01 * p.g;
  const double a5 = beta * p.g * p.a2;
  const double a6 = p.ct * beta * (p.v02 + p.ka * p.v01);
  const double a7 = beta * (p.v02 * p.a1 + p.ka * p.v01 * p.a2);
  const double a8 = beta * p.a2 * (p.a1 - p.a2);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-0.24, 0.24), vel(-0.5, 0.5), pr(0.1e6, 9.9e6),
      cur(-10.0, 10.0);
  for (int i = 0; i < 5000; ++i) {
    PlantState s;
    s.x1 = pos(rng);
    s.x2 = vel(rng);
    s.p1 = pr(rng);
    s.p2 = pr(rng);
    const double u = cur(rng);
    const PlantDerivative d = derivatives(p, s, u, 0.0);
    const ValveRoots r = valve_roots(p, s.p1, s.p2, u);
    const double h1 = a3 * r.r1 + a4 * r.r2 + a5 * (r.r2 - r.r1) * s.x1;
    const double h2 = a6 * (s.p2 - s.p1) - a7 * s.x2 + a8 * s.x1 * s.x2;
    const double lhs = reduced_g_xb3_rate(p, s, d);
    const double rhs = h1 * u + h2;
    EXPECT_NEAR(lhs, rhs, 1e-9 * (std::fabs(lhs) + std::fabs(rhs))) << "sample " << i;
    EXPECT_DOUBLE_EQ(d.x1, s.x2);
  }
}

TEST(CylinderModel, ValveIndexFunctionPicksTheMeteringEdges) {
  const PlantParameters p = nominal();
  const ValveRoots ext = valve_roots(p, 3e6, 4e6, 1.0);
  EXPECT_DOUBLE_EQ(ext.r1, std::sqrt(p.ps - 3e6));
  EXPECT_DOUBLE_EQ(ext.r2, std::sqrt(4e6 - p.pr));
  const ValveRoots ret = valve_roots(p, 3e6, 4e6, -1.0);
  EXPECT_DOUBLE_EQ(ret.r1, std::sqrt(3e6 - p.pr));
  EXPECT_DOUBLE_EQ(ret.r2, std::sqrt(p.ps - 4e6));
  // Out of range: never a negative square-root argument.
  const ValveRoots out = valve_roots(p, p.ps + 1e5, p.pr - 1e5, 1.0);
  EXPECT_EQ(out.r1, 0.0);
  EXPECT_EQ(out.r2, 0.0);
  const ValveRoots out2 = valve_roots(p, p.pr - 1e5, p.ps + 1e5, -1.0);
  EXPECT_EQ(out2.r1, 0.0);
  EXPECT_EQ(out2.r2, 0.0);
}

TEST(CylinderModel, PressureRatesDoNotPushPastTheBounds) {
  const PlantParameters p = nominal();
  PlantState s;
  // Chamber 1 at supply while the retracting piston compresses it: held at Ps (relief).
  s.p1 = p.ps;
  s.p2 = 5e6;
  s.x2 = -0.2;
  EXPECT_EQ(derivatives(p, s, 0.0, 0.0).p1, 0.0);
  // Chamber 2 at return while the retracting piston enlarges it: held at Pr (cavitation).
  s.p1 = 5e6;
  s.p2 = p.pr;
  s.x2 = -0.2;
  EXPECT_EQ(derivatives(p, s, 0.0, 0.0).p2, 0.0);
  // A rate back into the range is kept.
  s.x2 = 0.2;
  EXPECT_GT(derivatives(p, s, 0.0, 0.0).p2, 0.0);
}

TEST(CylinderModel, EndStopsStopMotionIntoThem) {
  const PlantParameters p = nominal();
  PlantState s = p.initial;
  s.x1 = p.x_max;
  s.x2 = 0.1;
  s.p1 = 9e6;  // pushes outwards
  s.p2 = 1e6;
  const PlantDerivative d = derivatives(p, s, 5.0, 0.0);
  EXPECT_EQ(d.x1, 0.0);
  EXPECT_EQ(d.x2, 0.0);
  // Flow into the blocked chamber only raises its pressure.
  EXPECT_GT(d.p1, 0.0);
  // Pulling away from the stop is free.
  s.p1 = 1e6;
  s.p2 = 9e6;
  EXPECT_LT(derivatives(p, s, 0.0, 0.0).x2, 0.0);
  // Same at the other stop.
  s.x1 = -p.x_max;
  s.x2 = -0.1;
  const PlantDerivative d2 = derivatives(p, s, -5.0, 0.0);
  EXPECT_EQ(d2.x1, 0.0);
  EXPECT_EQ(d2.x2, 0.0);
}

TEST(CylinderModel, FrictionOpposesMotion) {
  config::PlantParams cfg;
  cfg.mutable_valve()->set_enabled(false);
  cfg.mutable_friction()->set_viscous_n_s_per_m(2000.0);
  cfg.mutable_friction()->set_coulomb_n(300.0);
  const PlantParameters with = PlantParameters::from_config(cfg);
  const PlantParameters without = nominal();
  for (double v : {-0.3, -1e-3, 1e-3, 0.3}) {
    PlantState s = without.initial;
    s.x2 = v;
    const double extra = derivatives(with, s, 0.0, 0.0).x2 - derivatives(without, s, 0.0, 0.0).x2;
    const double expected = -(2000.0 * v + 300.0 * std::tanh(v / 1e-4)) / with.mass;
    EXPECT_NEAR(extra, expected, 1e-9 * std::fabs(expected)) << "v = " << v;
    EXPECT_LT(extra * v, 0.0) << "v = " << v;
  }
  PlantState rest = without.initial;
  EXPECT_EQ(with.friction.force(0.0), 0.0);
  EXPECT_NEAR(derivatives(with, rest, 0.0, 0.0).x2, 0.0, 1e-9);
}

TEST(CylinderModel, ValveLagIsASecondOrderFilterOfU) {
  const PlantParameters p = nominal(true);
  PlantState s = p.initial;
  s.spool_ma = 1.0;
  s.spool_rate_ma_per_s = 10.0;
  const PlantDerivative d = derivatives(p, s, 3.0, 0.0);
  const double wn = 2.0 * kPi * 80.0;
  EXPECT_DOUBLE_EQ(d.spool_ma, 10.0);
  EXPECT_NEAR(d.spool_rate, wn * wn * (3.0 - 1.0) - 2.0 * 0.7 * wn * 10.0, 1e-6);
  // The flows see the spool, not u.
  PlantState s0 = p.initial;  // spool at 0: no flow whatever u is
  EXPECT_EQ(derivatives(p, s0, 10.0, 0.0).p1, derivatives(p, s0, -10.0, 0.0).p1);
}

// derivative_and_stage() forms the RK4 stage state in a rearranged order for
// speed (cylinder_model.h); it must be base + a*derivative to rounding, inside
// the pressure range and past its bounds (where a held pressure stays at base),
// at the end stops, with the lag on and off.
TEST(CylinderModel, StageStateIsBasePlusScaledDerivative) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> pos(-0.26, 0.26), vel(-0.5, 0.5), pr(-0.5e6, 10.5e6),
      cur(-10.0, 10.0), rate(-2000.0, 2000.0), step(0.0, 1e-4);
  for (bool lag : {false, true}) {
    const PlantParameters p = nominal(lag);
    for (int i = 0; i < 20000; ++i) {
      PlantState s;
      s.x1 = std::clamp(pos(rng), -p.x_max, p.x_max);  // the stops hold x1 inside
      s.x2 = vel(rng);
      s.p1 = pr(rng);
      s.p2 = pr(rng);
      s.spool_ma = cur(rng);
      s.spool_rate_ma_per_s = rate(rng);
      PlantState base = s;
      base.p1 = pr(rng);
      base.p2 = pr(rng);
      const double u = cur(rng);
      const double a = step(rng);
      PlantState stage;
      const PlantDerivative d =
          lag ? derivative_and_stage<true>(p, s, u, 1000.0, base, a, &stage)
              : derivative_and_stage<false>(p, s, u, 1000.0, base, a, &stage);
      const PlantDerivative ref = derivatives(p, s, u, 1000.0);
      EXPECT_EQ(d.p1, ref.p1) << i;
      EXPECT_EQ(d.x2, ref.x2) << i;
      // Rounding of a handful of operations on terms up to |base| + a*|rate terms|.
      const double tol = 1e-14 * (std::fabs(base.p1) + std::fabs(base.p2) + 1e-4 * 1e10);
      EXPECT_NEAR(stage.p1, base.p1 + a * d.p1, tol) << i;
      EXPECT_NEAR(stage.p2, base.p2 + a * d.p2, tol) << i;
      if (d.p1 == 0.0) {
        EXPECT_EQ(stage.p1, base.p1) << i;
      }
      if (d.p2 == 0.0) {
        EXPECT_EQ(stage.p2, base.p2) << i;
      }
      EXPECT_EQ(stage.x1, base.x1 + a * d.x1) << i;
      EXPECT_EQ(stage.x2, base.x2 + a * d.x2) << i;
      EXPECT_EQ(stage.spool_ma, base.spool_ma + a * d.spool_ma) << i;
      EXPECT_EQ(stage.spool_rate_ma_per_s, base.spool_rate_ma_per_s + a * d.spool_rate) << i;
    }
  }
}

}  // namespace
}  // namespace ehs::plant
