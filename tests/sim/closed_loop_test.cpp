// Closed-loop behaviour on the full plant (valve lag, 10 Hz pressure filter,
// standard sensor noise): the claims of issue 2 and the model doc section 4.

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "controller/model_coefficients.h"
#include "sim/closed_loop.h"
#include "sim/table1.h"

namespace ehs::sim {
namespace {

config::Scenario scenario(const std::string& file, const std::string& gains, bool noisy) {
  config::Scenario s = config::load_scenario(file);
  config::apply_gains_preset(config::gains_preset_file(gains), &s);
  s.mutable_sensor()->set_noise_enabled(noisy);
  return s;
}

class PaperCondition : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperCondition, RobustLawsTrackHundredTimesBetterThanPidWithoutSaturating) {
  const config::Scenario s = scenario(GetParam(), "stable", true);
  const auto pid = run_closed_loop(s, "pid").metrics;
  for (const char* law : {"drc", "narc"}) {
    const auto m = run_closed_loop(s, law).metrics;
    EXPECT_LT(100.0 * m.mean_error_mm, pid.mean_error_mm) << law;
    EXPECT_LT(m.saturated_percent, 1.0) << law << ": sustained saturation";
    EXPECT_LT(std::abs(m.phase_lag_deg), 0.05 * std::abs(pid.phase_lag_deg)) << law;
  }
  // PID is the paper's weak baseline: millimetres of error.
  EXPECT_GT(pid.mean_error_mm, 3.0);
  EXPECT_LT(pid.mean_error_mm, 6.0);
}

TEST_P(PaperCondition, NarcMeetsTheIssueTargetsWithSensorNoise) {
  const auto m = run_closed_loop(scenario(GetParam(), "stable", true), "narc").metrics;
  EXPECT_LE(m.mean_error_mm, 0.005);
  EXPECT_LE(m.max_error_after_settle_mm, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Table1, PaperCondition,
                         ::testing::Values("condition1_nominal.pbtxt",
                                           "condition2_sudden_load.pbtxt",
                                           "condition3_variation_load.pbtxt"));

TEST(ClosedLoop, LoadStepIsRejectedQuickly) {
  const config::Scenario s = scenario("condition2_sudden_load.pbtxt", "stable", true);
  for (const char* law : {"drc", "narc"}) {
    double peak = 0.0, late = 0.0;
    RunOptions o;
    o.on_sample = [&](const LoopSample& x) {
      const double e = std::abs(x.reference.xd - x.truth.x1);
      if (x.t >= 10.0 && x.t < 10.5) peak = std::max(peak, e);
      if (x.t >= 10.5 && x.t < 11.0) late = std::max(late, e);
    };
    run_closed_loop(s, law, o);
    EXPECT_LT(peak, 0.3e-3) << law;   // a 5 kN step barely visible
    EXPECT_LT(late, 0.02e-3) << law;  // and gone within half a second
    EXPECT_GT(peak, 0.0);
  }
}

TEST(ClosedLoop, NarcEstimatesStayInsideTheirBoundsAndTrackTheLoad) {
  const config::Scenario s = scenario("condition3_variation_load.pbtxt", "stable", true);
  const double mass = s.controller().nominal_model().load_mass_kg();
  double dhat_error_late = 0.0;
  const auto c = control::ModelCoefficients::from(s.controller().nominal_model());
  const std::array<double, 9> nominal = {c.ag[0],  c.ag[1],  c.ag[2],  c.ah1[0], c.ah1[1],
                                         c.ah1[2], c.ah2[0], c.ah2[1], c.ah2[2]};
  bool inside = true;
  bool moved = false;
  RunOptions o;
  o.on_sample = [&](const LoopSample& x) {
    const auto& th = x.control.telemetry.theta;
    for (int i = 0; i < 9; ++i) {
      const double half = 0.2 * std::abs(nominal[i]) * (1 + 1e-12);
      if (std::abs(th[i] - nominal[i]) > half) inside = false;
      if (th[i] != nominal[i]) moved = true;
    }
    // d = -fL/m: after the step the estimate sits near -250 m/s^2.
    if (x.t > 12.0) {
      dhat_error_late =
          std::max(dhat_error_late, std::abs(x.control.telemetry.dhat + x.load_force_n / mass));
    }
  };
  run_closed_loop(s, "narc", o);
  EXPECT_TRUE(inside);
  EXPECT_TRUE(moved);
  EXPECT_LT(dhat_error_late, 0.2 * 250.0);
}

TEST(ClosedLoop, NarcBeatsDrcWhereTheValveModelIsWrong) {
  for (const char* probe : {"probes/valve_gain_minus30.pbtxt", "probes/supply_8mpa.pbtxt"}) {
    const config::Scenario s = scenario(probe, "stable", true);
    const auto drc = run_closed_loop(s, "drc").metrics;
    const auto narc = run_closed_loop(s, "narc").metrics;
    EXPECT_LT(narc.mean_error_mm, 0.5 * drc.mean_error_mm) << probe;
  }
}

// Known behaviour, kept visible on purpose: the paper's gains read literally in
// SI units make DRC and NARC a +-10 mA relay on sign(z3) (model doc section 3).
TEST(ClosedLoop, PaperPresetIsARelayAndNarcEqualsDrc) {
  const config::Scenario s = scenario("condition1_nominal.pbtxt", "paper", false);
  const auto drc = run_closed_loop(s, "drc").metrics;
  const auto narc = run_closed_loop(s, "narc").metrics;
  EXPECT_GT(drc.saturated_percent, 95.0);
  EXPECT_EQ(drc.mean_error_mm, narc.mean_error_mm);
  EXPECT_EQ(drc.max_error_mm, narc.max_error_mm);
}

TEST(ClosedLoop, StableGainsFileEqualsTheSchemaDefaults) {
  config::Scenario with_file;
  config::apply_gains_preset(config::gains_preset_file("stable"), &with_file);
  const config::Scenario defaults;
  const auto same = [](const config::RobustGains& f, const config::RobustGains& d) {
    EXPECT_EQ(f.k1(), d.k1());
    EXPECT_EQ(f.eta2(), d.eta2());
    EXPECT_EQ(f.eta3(), d.eta3());
    EXPECT_EQ(f.eps_g(), d.eps_g());
    EXPECT_EQ(f.eps_h1(), d.eps_h1());
    EXPECT_EQ(f.eps_h2(), d.eps_h2());
    EXPECT_EQ(f.eps_d(), d.eps_d());
    EXPECT_EQ(f.eps_e(), d.eps_e());
  };
  same(with_file.controller().drc(), defaults.controller().drc());
  same(with_file.controller().narc(), defaults.controller().narc());
  EXPECT_EQ(with_file.controller().pid().kp_ma_per_m(), defaults.controller().pid().kp_ma_per_m());
}

TEST(ClosedLoop, SubStepHalvingLeavesTheMetricsUnchanged) {
  config::Scenario s = scenario("condition2_sudden_load.pbtxt", "stable", true);
  const double h = s.plant().integration_substep_s();
  const auto coarse = run_closed_loop(s, "narc").metrics;
  s.mutable_plant()->set_integration_substep_s(h / 2);
  const auto fine = run_closed_loop(s, "narc").metrics;
  EXPECT_NEAR(coarse.mean_error_mm, fine.mean_error_mm, 1e-3 * fine.mean_error_mm);
  EXPECT_NEAR(coarse.max_error_mm, fine.max_error_mm, 1e-3 * fine.max_error_mm);
}

}  // namespace
}  // namespace ehs::sim

namespace ehs::sim {
namespace {

// Bumpless switching at a sample boundary (issue 4): the valve current is
// continuous across the switch and the tracking error stays bounded.
TEST(LawSwitching, CurrentIsContinuousAndTrackingBoundedAcrossSwitches) {
  config::Scenario s = config::load_scenario("condition1_nominal.pbtxt");
  s.mutable_sensor()->set_noise_enabled(true);
  s.set_duration_s(8.0);
  const std::pair<double, const char*> plan[] = {{2.0, "pid"}, {4.0, "drc"}, {6.0, "narc"}};
  for (const auto& [t, law] : plan) {
    auto* sw = s.add_law_switch();
    sw->set_time_s(t);
    sw->set_law(law);
  }
  double typical_du = 0.0, max_jump = 0.0, worst_error_after_return = 0.0;
  double u_prev = 0.0;
  std::uint64_t n = 0;
  RunOptions o;
  o.on_sample = [&](const LoopSample& x) {
    const double du = std::abs(x.u_applied_ma - u_prev);
    const bool at_switch = x.k == 2000 || x.k == 4000 || x.k == 6000;
    if (at_switch) {
      max_jump = std::max(max_jump, du);
    } else if (x.k > 100) {
      typical_du += du;
      ++n;
    }
    if (x.t > 6.5) {
      worst_error_after_return = std::max(worst_error_after_return, std::abs(x.reference.xd - x.truth.x1));
    }
    u_prev = x.u_applied_ma;
  };
  run_closed_loop(s, "narc", o);
  typical_du /= static_cast<double>(n);
  EXPECT_LT(max_jump, 0.2) << "mA jump at a switch";
  EXPECT_LT(worst_error_after_return, 0.3e-3) << "NARC after PID and DRC";
}

// Before, ehs-sim switched the law but never told its supervisor, whose
// active law stayed the initial one.
TEST(LawSwitching, TheSupervisorIsToldOfEveryScheduledSwitch) {
  config::Scenario s = config::load_scenario("condition1_nominal.pbtxt");
  s.set_duration_s(0.5);
  for (const auto& [t, law] : {std::pair<double, const char*>{0.1, "pid"}, {0.3, "drc"}}) {
    auto* sw = s.add_law_switch();
    sw->set_time_s(t);
    sw->set_law(law);
  }
  EXPECT_EQ(run_closed_loop(s, "narc").active_law, "drc");
  s.clear_law_switch();
  EXPECT_EQ(run_closed_loop(s, "narc").active_law, "narc");
}

TEST(LawSwitching, UnknownLawInTheScheduleIsRefusedUpFront) {
  config::Scenario s;
  s.add_law_switch()->set_law("lqr");
  EXPECT_THROW(run_closed_loop(s, "narc"), std::invalid_argument);
}

}  // namespace
}  // namespace ehs::sim

// ehs-rig table1: a run that fails stops the table; no case starts after it.
TEST(Table1, AFailingCaseStopsTheTableAndItsErrorComesBack) {
  const auto cases = ehs::sim::table1_cases("stable");
  ASSERT_EQ(cases.size(), 18u);
  std::vector<std::size_t> ran;
  const auto runner = [&](const ehs::run::Table1Case& c) {
    const auto i = static_cast<std::size_t>(&c - cases.data());
    ran.push_back(i);
    if (i == 2) throw std::runtime_error("case 2 failed");
    return ehs::run::TrackingMetrics{};
  };
  try {
    ehs::sim::run_table1(cases, runner, 1);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "case 2 failed");
  }
  EXPECT_EQ(ran, (std::vector<std::size_t>{0, 1, 2}));
}
