// HydraulicPlant: the physics checks of model doc section 5, the limits, the
// valve lag, friction, load and the integrator's bookkeeping.

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "plant_sim/hydraulic_plant.h"

namespace ehs::plant {
namespace {

constexpr double kT = 1e-3;  // control period, s
constexpr double kPi = 3.141592653589793;

config::PlantParams plant_config(bool lag = true) {
  config::PlantParams cfg;
  cfg.mutable_valve()->set_enabled(lag);
  return cfg;
}

void run(HydraulicPlant* plant, double u, double duration, double dt = kT) {
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < n; ++k) plant->step(u, dt);
}

// Steady motion at zero load (model doc section 5: v ~ g*u*sqrt(dP)/A): equal
// pressure forces (A1*P1 = A2*P2) and the same piston velocity through both
// metering edges of eq. (3).
double expected_velocity(const PlantParameters& p, double u) {
  const double k2 = p.ka * p.ka;
  const double k3 = k2 * p.ka;
  if (u >= 0.0) {
    // Supply -> 1 over sqrt(Ps - P1), 2 -> return over sqrt(P2 - Pr) = kA*sqrt(Ps - P1).
    const double p2 = (k2 * p.ps + p.pr) / (1.0 + k3);
    return p.g * u * std::sqrt(p.ps - p.ka * p2) / p.a1;
  }
  // Supply -> 2 over sqrt(Ps - P2), 1 -> return over sqrt(P1 - Pr) = sqrt(Ps - P2)/kA.
  const double p2 = (p.ps + k2 * p.pr) / (1.0 + k3);
  return p.g * u * std::sqrt(p.ps - p2) / p.a2;
}

TEST(HydraulicPlant, WithZeroCurrentAndNoLeakageThePistonStaysPut) {
  for (double x0 : {0.0, 0.1, -0.2}) {
    config::PlantParams cfg = plant_config();
    cfg.set_leakage_m3_per_s_pa(0.0);
    cfg.set_initial_position_m(x0);
    HydraulicPlant plant(cfg, {});
    run(&plant, 0.0, 2.0);
    EXPECT_NEAR(plant.state().x1, x0, 1e-12) << "x0 = " << x0;
    EXPECT_NEAR(plant.state().x2, 0.0, 1e-12) << "x0 = " << x0;
    EXPECT_NEAR(plant.state().p1, plant.parameters().initial.p1, 1e-3) << "x0 = " << x0;
  }
}

TEST(HydraulicPlant, StepInCurrentGivesTheExpectedSteadyVelocity) {
  for (double u : {2.0, 5.0, -2.0, -5.0}) {
    HydraulicPlant plant(plant_config(), {});
    run(&plant, u, 0.4);
    const double v = expected_velocity(plant.parameters(), u);
    EXPECT_NEAR(plant.state().x2, v, 0.01 * std::fabs(v)) << "u = " << u;
  }
}

TEST(HydraulicPlant, PressuresNeverLeaveSupplyAndReturnUnderRandomBangBang) {
  for (bool lag : {false, true}) {
    config::PlantParams cfg = plant_config(lag);
    // The valve lag softens the reversals; a heavier load makes them hit the bounds again.
    if (lag) cfg.set_load_mass_kg(500.0);
    HydraulicPlant plant(cfg, {});
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<int> hold(2, 20);  // samples per level
    const PlantParameters& p = plant.parameters();
    double lowest = p.ps;
    double highest = p.pr;
    double u = 10.0;
    int left = hold(rng);
    for (int k = 0; k < 4000; ++k) {
      if (--left == 0) {
        u = -u;
        left = hold(rng);
      }
      plant.step(u, kT);
      const PlantState& s = plant.state();
      lowest = std::min({lowest, s.p1, s.p2});
      highest = std::max({highest, s.p1, s.p2});
      ASSERT_TRUE(std::isfinite(s.x1) && std::isfinite(s.x2)) << "k = " << k;
      ASSERT_LE(std::fabs(s.x1), p.x_max);
    }
    EXPECT_GE(lowest, p.pr) << "lag " << lag;
    EXPECT_LE(highest, p.ps) << "lag " << lag;
    // The reversals do drive a chamber onto a bound, so the clamp was exercised.
    EXPECT_TRUE(lowest == p.pr || highest == p.ps) << "lag " << lag << ": " << lowest << " .. "
                                                   << highest;
  }
}

// Defence in depth (issue 11): whatever current a command carries, the valve
// opens no further than its rated current, and a non-finite one is a null.
TEST(HydraulicPlant, CurrentBeyondTheRatedValveCurrentActsAsTheRatedCurrent) {
  const config::LoadProfile load;
  for (const bool lag : {true, false}) {
    HydraulicPlant huge(plant_config(lag), load);
    HydraulicPlant rated(plant_config(lag), load);
    const double limit = huge.parameters().rated_current_ma;
    ASSERT_EQ(limit, config::PlantParams().valve_rated_current_ma());
    for (const double u : {8.0 * limit, 1e300, -1e9}) {
      huge.reset();
      rated.reset();
      run(&huge, u, 0.05);
      run(&rated, std::copysign(limit, u), 0.05);
      EXPECT_EQ(huge.state().x1, rated.state().x1) << "u = " << u << ", lag " << lag;
      EXPECT_EQ(huge.state().x2, rated.state().x2) << "u = " << u << ", lag " << lag;
    }
    EXPECT_EQ(huge.applied_current_ma(3.0), 3.0);
    EXPECT_EQ(huge.applied_current_ma(-25.0), -limit);
    EXPECT_EQ(huge.applied_current_ma(std::nan("")), 0.0);
    EXPECT_EQ(huge.applied_current_ma(-HUGE_VAL), 0.0);
  }
  config::PlantParams small = plant_config();
  small.set_valve_rated_current_ma(2.0);
  const HydraulicPlant two_ma(small, load);
  EXPECT_EQ(two_ma.applied_current_ma(8.0), 2.0);
}

TEST(HydraulicPlant, EndStopsHoldThePistonInsideTheStroke) {
  HydraulicPlant plant(plant_config(), {});
  const double x_max = plant.parameters().x_max;
  bool reached = false;
  for (int k = 0; k < 3000; ++k) {
    plant.step(10.0, kT);
    ASSERT_LE(plant.state().x1, x_max);
    if (plant.state().x1 == x_max) {
      reached = true;
      EXPECT_EQ(plant.state().x2, 0.0) << "k = " << k;
    }
  }
  EXPECT_TRUE(reached);
  // Pressure keeps building in the blocked chamber up to supply, never past it.
  EXPECT_LE(plant.state().p1, plant.parameters().ps);
  EXPECT_GT(plant.state().p1, 0.9 * plant.parameters().ps);
  reached = false;
  for (int k = 0; k < 5000; ++k) {
    plant.step(-10.0, kT);
    ASSERT_GE(plant.state().x1, -x_max);
    if (plant.state().x1 == -x_max) {
      reached = true;
      EXPECT_EQ(plant.state().x2, 0.0) << "k = " << k;
    }
  }
  EXPECT_TRUE(reached);
}

TEST(HydraulicPlant, ValveLagDelaysTheResponseButReachesTheSameVelocity) {
  HydraulicPlant lagged(plant_config(true), {});
  HydraulicPlant direct(plant_config(false), {});
  run(&lagged, 4.0, 3e-3);
  run(&direct, 4.0, 3e-3);
  // 3 ms is a quarter of the 80 Hz valve period: the spool is still opening.
  EXPECT_LT(lagged.state().x1, 0.5 * direct.state().x1);
  EXPECT_LT(lagged.state().spool_ma, 4.0);
  EXPECT_EQ(direct.state().spool_ma, 4.0);
  run(&lagged, 4.0, 0.4);
  run(&direct, 4.0, 0.4);
  EXPECT_NEAR(lagged.state().x2, direct.state().x2, 1e-3 * direct.state().x2);
  EXPECT_NEAR(lagged.state().spool_ma, 4.0, 1e-6);
}

TEST(HydraulicPlant, SpoolStepOvershootMatchesTheConfiguredDamping) {
  config::PlantParams cfg = plant_config(true);
  cfg.mutable_valve()->set_damping(0.5);
  HydraulicPlant plant(cfg, {});
  double peak = 0.0;
  for (int k = 0; k < 300; ++k) {
    plant.step(5.0, 1e-4);
    peak = std::max(peak, plant.state().spool_ma);
  }
  const double zeta = 0.5;
  const double overshoot = std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta));  // 16.3 %
  EXPECT_NEAR(peak / 5.0 - 1.0, overshoot, 0.003);
}

TEST(HydraulicPlant, ResetRestoresTheInitialConditionAndRunsRepeatExactly) {
  config::LoadProfile load;
  load.add_sine()->set_amplitude_n(500.0);
  HydraulicPlant plant(plant_config(), load);
  const PlantState initial = plant.state();
  auto trajectory = [&] {
    std::vector<double> x;
    for (int k = 0; k < 300; ++k) {
      plant.step(3.0 * std::sin(0.05 * k), kT);
      x.push_back(plant.state().x1);
      x.push_back(plant.state().p2);
    }
    return x;
  };
  const std::vector<double> first = trajectory();
  plant.reset();
  EXPECT_EQ(plant.time(), 0.0);
  EXPECT_EQ(plant.state().x1, initial.x1);
  EXPECT_EQ(plant.state().p1, initial.p1);
  EXPECT_EQ(plant.state().spool_ma, 0.0);
  EXPECT_EQ(trajectory(), first);
}

TEST(HydraulicPlant, TimeLandsOnMultiplesOfThePeriod) {
  HydraulicPlant plant(plant_config(), {});
  for (int k = 1; k <= 20000; ++k) {
    plant.step(0.0, kT);
    if (k % 1000 == 0) {
      ASSERT_EQ(plant.time(), static_cast<double>(k / 1000)) << "k = " << k;
    }
  }
}

TEST(HydraulicPlant, APeriodThatIsNotAMultipleOfTheSubstepIsIntegratedExactly) {
  // 1.23 ms = 24 sub-steps of 50 us + 30 us: compare with a much finer run.
  config::PlantParams coarse_cfg = plant_config();
  coarse_cfg.set_integration_substep_s(50e-6);
  HydraulicPlant coarse(coarse_cfg, {});
  config::PlantParams fine_cfg = plant_config();
  fine_cfg.set_integration_substep_s(1e-6);
  HydraulicPlant fine(fine_cfg, {});
  for (int k = 0; k < 100; ++k) {
    coarse.step(4.0, 1.23e-3);
    fine.step(4.0, 1.23e-3);
  }
  EXPECT_NEAR(coarse.time(), 0.123, 1e-15);
  EXPECT_NEAR(coarse.state().x1, fine.state().x1, 1e-10);
  EXPECT_NEAR(coarse.state().p1, fine.state().p1, 5.0);
}

TEST(HydraulicPlant, RejectsANonPositivePeriod) {
  HydraulicPlant plant(plant_config(), {});
  EXPECT_THROW(plant.step(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(plant.step(1.0, -1e-3), std::invalid_argument);
}

TEST(HydraulicPlant, ViscousFrictionLowersTheSteadyVelocity) {
  config::PlantParams cfg = plant_config();
  cfg.mutable_friction()->set_viscous_n_s_per_m(2e4);
  HydraulicPlant with(cfg, {});
  HydraulicPlant without(plant_config(), {});
  run(&with, 5.0, 0.4);
  run(&without, 5.0, 0.4);
  EXPECT_GT(with.state().x2, 0.0);
  EXPECT_LT(with.state().x2, 0.99 * without.state().x2);
  // Steady: the pressure force carries the friction, A1 p1 - A2 p2 = b v.
  const PlantParameters& p = with.parameters();
  EXPECT_NEAR(p.a1 * with.state().p1 - p.a2 * with.state().p2, 2e4 * with.state().x2,
              1e-3 * 2e4 * with.state().x2);
}

TEST(HydraulicPlant, StiffCoulombFrictionShortensTheSubstepAndStaysStable) {
  config::PlantParams cfg = plant_config();
  cfg.mutable_friction()->set_coulomb_n(500.0);  // slope 500 N / 1e-4 m/s = 5e6 N s/m
  HydraulicPlant plant(cfg, {});
  const double rate = 5e6 / plant.parameters().mass;
  EXPECT_LE(plant.effective_substep_s(), 1.0 / rate);
  EXPECT_LT(plant.effective_substep_s(), cfg.integration_substep_s());
  HydraulicPlant free_plant(plant_config(), {});
  run(&plant, 3.0, 0.3);
  run(&free_plant, 3.0, 0.3);
  ASSERT_TRUE(std::isfinite(plant.state().x2));
  EXPECT_GT(plant.state().x2, 0.0);
  EXPECT_LT(plant.state().x2, free_plant.state().x2);
  // Steady: the pressure force carries the (saturated) Coulomb force.
  const PlantParameters& p = plant.parameters();
  EXPECT_NEAR(p.a1 * plant.state().p1 - p.a2 * plant.state().p2, 500.0, 1.0);
}

TEST(HydraulicPlant, PositiveLoadOpposesExtensionAndIsCarriedByThePressures) {
  config::PlantParams cfg = plant_config();
  cfg.mutable_friction()->set_viscous_n_s_per_m(5e4);  // damps the hydraulic spring
  cfg.set_leakage_m3_per_s_pa(0.0);
  config::LoadProfile load;
  load.set_constant_n(5000.0);
  HydraulicPlant plant(cfg, load);
  EXPECT_EQ(plant.load_force_n(), 5000.0);
  run(&plant, 0.0, 1.0);
  const PlantParameters& p = plant.parameters();
  EXPECT_LT(plant.state().x1, 0.0);  // pushed in against the oil column
  EXPECT_NEAR(p.a1 * plant.state().p1 - p.a2 * plant.state().p2, 5000.0, 5.0);
  EXPECT_NEAR(plant.true_xb3(), 5000.0 / p.mass, 0.25);
  EXPECT_DOUBLE_EQ(plant.true_xb3(), (p.a1 * plant.state().p1 - p.a2 * plant.state().p2) / p.mass);
}

TEST(HydraulicPlant, ALoadStepInsideAPeriodActsAtItsOwnTime) {
  // A 5 kN step at 10.52 ms, inside a period and off the sub-step grid. The
  // plant must split the period there itself: the same as a reference whose
  // periods end at 10.52 ms, and unlike a plant that applies it at 11 ms.
  config::LoadProfile load;
  auto* step = load.add_step();
  step->set_time_s(10.52e-3);
  step->set_force_n(5000.0);
  config::LoadProfile late = load;
  late.mutable_step(0)->set_time_s(11e-3);
  HydraulicPlant plant(plant_config(), load);
  HydraulicPlant reference(plant_config(), load);
  HydraulicPlant delayed(plant_config(), late);
  for (int k = 0; k < 40; ++k) {
    plant.step(2.0, kT);
    delayed.step(2.0, kT);
    if (k == 10) {
      reference.step(2.0, 0.52e-3);
      reference.step(2.0, 0.48e-3);
    } else {
      reference.step(2.0, kT);
    }
    ASSERT_NEAR(plant.state().x1, reference.state().x1, 1e-13) << "k = " << k;
    ASSERT_NEAR(plant.state().x2, reference.state().x2, 1e-10) << "k = " << k;
    ASSERT_NEAR(plant.state().p1, reference.state().p1, 1e-3) << "k = " << k;
  }
  EXPECT_GT(std::fabs(plant.state().x2 - delayed.state().x2), 1e-4);
  EXPECT_EQ(plant.load_force_n(), 5000.0);
}

TEST(HydraulicPlant, LoadForceReportsTheProfileAtThePlantTime) {
  config::LoadProfile load;
  auto* step = load.add_step();
  step->set_time_s(0.01);
  step->set_force_n(-300.0);
  HydraulicPlant plant(plant_config(), load);
  run(&plant, 0.0, 0.009);
  EXPECT_EQ(plant.load_force_n(), 0.0);
  run(&plant, 0.0, 0.001);
  EXPECT_EQ(plant.load_force_n(), -300.0);
}

}  // namespace
}  // namespace ehs::plant
