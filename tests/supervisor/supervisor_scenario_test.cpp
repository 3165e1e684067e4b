// Scripted scenarios of the Supervisor facade with injected time (no DDS).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "supervisor/time_text.h"
#include "tests/supervisor/supervisor_script.h"

namespace ehs::supervisor {
namespace {

using test::kSampleTime;
using test::SupervisorScript;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

config::SupervisorConfig position_hold_config() {
  config::SupervisorConfig c;
  c.set_safe_state(config::SupervisorConfig::POSITION_HOLD);
  return c;
}

config::SupervisorConfig miss_config(unsigned tolerated, unsigned escalate,
                                     config::MissPolicy::Escalation how) {
  config::SupervisorConfig c;
  c.mutable_miss_policy()->set_tolerated_misses(tolerated);
  c.mutable_miss_policy()->set_escalate_after_misses(escalate);
  c.mutable_miss_policy()->set_escalation(how);
  return c;
}

TEST(SupervisorScenario, BringUpThenRequestsPassUnchanged) {
  SupervisorScript s;
  auto out = s.sample(3.0);
  EXPECT_EQ(out.mode, Mode::kStandby);  // the first valid measurement
  EXPECT_EQ(out.u_ma, 0.0);
  EXPECT_EQ(out.source, CommandSource::kIdle);

  out = s.command(CommandKind::kArm, 3.0);
  ASSERT_TRUE(out.ack.has_value());
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.ack->request_id, 1u);
  EXPECT_EQ(out.mode, Mode::kArmed);
  EXPECT_EQ(out.u_ma, 0.0);  // armed is not running

  out = s.command(CommandKind::kStart, 3.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason, "running with narc");
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.u_ma, 3.0);
  EXPECT_EQ(out.source, CommandSource::kRequest);

  for (int i = 0; i < 200; ++i) {
    const double u = 9.87 * std::sin(0.37 * i);
    out = s.sample(u);
    ASSERT_EQ(out.u_ma, u);
    ASSERT_FALSE(out.limited);
    ASSERT_FALSE(out.ack.has_value());
  }
  out = s.sample(12.0);  // beyond the limit, within the out-of-range factor
  EXPECT_EQ(out.u_ma, 10.0);
  EXPECT_EQ(out.requested_u_ma, 12.0);
  EXPECT_TRUE(out.limited);
  EXPECT_EQ(out.counters.saturated, 1u);
  EXPECT_EQ(out.counters.commands_accepted, 2u);
}

TEST(SupervisorScenario, ControllerLostGoesToTheSafeStateWithinOneSample) {
  SupervisorScript s;
  s.bring_up(5.0);
  EXPECT_EQ(s.sample(5.0).u_ma, 5.0);
  s.alive = false;
  const double t_lost = s.t();
  const auto out = s.sample(5.0);  // even a request that arrives is not used
  EXPECT_EQ(out.mode, Mode::kFault);
  EXPECT_EQ(out.u_ma, 0.0);
  EXPECT_EQ(out.source, CommandSource::kSafeNull);
  EXPECT_EQ(out.fault_reason, "controller lost at " + time_text(t_lost));
  ASSERT_TRUE(out.new_fault.has_value());
  EXPECT_EQ(out.new_fault->cause, FaultCause::kControllerLost);
  EXPECT_EQ(out.counters.faults_latched, 1u);
}

TEST(SupervisorScenario, ControllerLostWithPositionHoldHoldsTheEntryPosition) {
  SupervisorScript s(position_hold_config());
  s.plant.x1 = 0.1;
  s.bring_up(5.0);
  s.alive = false;
  auto out = s.sample(5.0);
  EXPECT_EQ(out.mode, Mode::kFault);
  EXPECT_EQ(out.source, CommandSource::kPositionHold);
  EXPECT_EQ(out.u_ma, 0.0);  // at the hold position, at rest
  s.plant.x1 = 0.09;         // it sags by 10 mm: the hold pushes back
  out = s.sample();
  EXPECT_NEAR(out.u_ma, 150.0 * 0.01, 1e-12);
  s.plant.x1 = 0.0;          // far off: the fallback's own 2 mA limit
  EXPECT_EQ(s.sample().u_ma, 2.0);
}

TEST(SupervisorScenario, FaultLatchesUntilResetThenArmAndStartResume) {
  SupervisorScript s;
  s.bring_up(4.0);
  s.alive = false;
  const std::string lost_at = time_text(s.t());
  s.sample(4.0);
  s.alive = true;
  for (int i = 0; i < 200; ++i) {  // the controller is back: nothing restarts by itself
    const auto out = s.sample(4.0);
    ASSERT_EQ(out.mode, Mode::kFault);
    ASSERT_EQ(out.u_ma, 0.0);
  }
  auto out = s.command(CommandKind::kStart, 4.0);
  EXPECT_FALSE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason,
            "cannot start: fault latched (controller lost at " + lost_at + "); reset first");
  out = s.command(CommandKind::kArm, 4.0);
  EXPECT_FALSE(out.ack->accepted);
  EXPECT_EQ(out.mode, Mode::kFault);

  out = s.command(CommandKind::kReset, 4.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason,
            "reset: cleared (controller lost at " + lost_at + "); arm then start to resume");
  EXPECT_EQ(out.mode, Mode::kStandby);
  EXPECT_EQ(out.u_ma, 0.0);
  EXPECT_TRUE(out.fault_reason.empty());

  out = s.command(CommandKind::kStart, 4.0);  // reset is not re-arm
  EXPECT_FALSE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason, "cannot start: not armed (mode STANDBY); arm first");
  EXPECT_TRUE(s.command(CommandKind::kArm, 4.0).ack->accepted);
  out = s.command(CommandKind::kStart, 4.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.u_ma, 4.0);
  EXPECT_EQ(s.sample(-2.5).u_ma, -2.5);
}

TEST(SupervisorScenario, BadRequestsAreRejectedCountedAndTreatedAsMissing) {
  SupervisorScript s;  // tolerates 3 misses: each bad one is answered with the held 2 mA
  s.bring_up(2.0);
  const auto bad = [&](ValveRequest r, RequestRejection why) {
    const auto out = s.sample_with(r);
    EXPECT_EQ(out.request_rejected, why) << to_string(why);
    EXPECT_EQ(out.source, CommandSource::kHeldRequest) << to_string(why);
    EXPECT_EQ(out.u_ma, 2.0) << to_string(why);
    EXPECT_EQ(out.consecutive_misses, 1u);
    const auto good = s.sample(2.0);
    EXPECT_EQ(good.source, CommandSource::kRequest);
    EXPECT_EQ(good.consecutive_misses, 0u);
  };
  const double T = kSampleTime;
  bad({kNaN, s.k, s.t()}, RequestRejection::kNonFinite);
  bad({kInf, s.k, s.t()}, RequestRejection::kNonFinite);
  bad({-kInf, s.k, s.t()}, RequestRejection::kNonFinite);
  bad({1.0, s.k, kNaN}, RequestRejection::kNonFinite);
  bad({1e300, s.k, s.t()}, RequestRejection::kOutOfRange);
  bad({2.0, s.k - 1, s.t() - T}, RequestRejection::kDuplicate);   // the last one again
  bad({2.0, s.k - 3, s.t() - T}, RequestRejection::kOutOfOrder);
  bad({2.0, s.k, s.t() - 3 * T}, RequestRejection::kStale);
  bad({2.0, s.k, s.t() + 3 * T}, RequestRejection::kFuture);

  const auto& c = s.last.counters;
  EXPECT_EQ(c.rejected(RequestRejection::kNonFinite), 4u);
  EXPECT_EQ(c.rejected(RequestRejection::kOutOfRange), 1u);
  EXPECT_EQ(c.rejected(RequestRejection::kDuplicate), 1u);
  EXPECT_EQ(c.rejected(RequestRejection::kOutOfOrder), 1u);
  EXPECT_EQ(c.rejected(RequestRejection::kStale), 1u);
  EXPECT_EQ(c.rejected(RequestRejection::kFuture), 1u);
  EXPECT_EQ(c.rejected_total(), 9u);
  EXPECT_EQ(c.missed_requests, 9u);
  EXPECT_EQ(c.held_commands, 9u);
  EXPECT_EQ(s.last.mode, Mode::kRunning);
}

TEST(SupervisorScenario, MissPolicyHoldsThenSafeThenFaultsAtItsThresholds) {
  SupervisorScript s(miss_config(3, 6, config::MissPolicy::FAULT));
  s.bring_up(4.0);
  EXPECT_EQ(s.sample(4.0).u_ma, 4.0);
  for (unsigned miss = 1; miss <= 3; ++miss) {  // tolerated: the last command is held
    const auto out = s.sample();
    EXPECT_EQ(out.u_ma, 4.0) << miss;
    EXPECT_EQ(out.source, CommandSource::kHeldRequest);
    EXPECT_EQ(out.consecutive_misses, miss);
    EXPECT_EQ(out.mode, Mode::kRunning);
  }
  for (unsigned miss = 4; miss <= 5; ++miss) {  // past tolerated: safe state, still RUNNING
    const auto out = s.sample();
    EXPECT_EQ(out.u_ma, 0.0) << miss;
    EXPECT_EQ(out.source, CommandSource::kSafeNull);
    EXPECT_EQ(out.mode, Mode::kRunning);
  }
  const double t6 = s.t();
  const auto out = s.sample();  // miss 6: escalate
  EXPECT_EQ(out.mode, Mode::kFault);
  EXPECT_EQ(out.u_ma, 0.0);
  EXPECT_EQ(out.fault_reason,
            "6 consecutive valve requests missing or rejected at " + time_text(t6));
  EXPECT_EQ(out.new_fault->cause, FaultCause::kRequestsMissed);
  EXPECT_EQ(out.counters.missed_requests, 6u);
  EXPECT_EQ(out.counters.held_commands, 3u);
}

TEST(SupervisorScenario, MissPolicyResumesWhenRequestsReturnBeforeEscalation) {
  SupervisorScript s(miss_config(1, 10, config::MissPolicy::FAULT));
  s.bring_up(4.0);
  EXPECT_EQ(s.sample().source, CommandSource::kHeldRequest);
  EXPECT_EQ(s.sample().source, CommandSource::kSafeNull);
  const auto out = s.sample(-3.0);
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.u_ma, -3.0);
  EXPECT_EQ(out.consecutive_misses, 0u);
}

TEST(SupervisorScenario, MissPolicyEscalationHoldNeedsStartToResume) {
  SupervisorScript s(miss_config(2, 4, config::MissPolicy::HOLD));
  s.bring_up(4.0);
  for (int i = 0; i < 3; ++i) s.sample();
  auto out = s.sample();
  EXPECT_EQ(out.mode, Mode::kHold);
  EXPECT_EQ(out.mode_reason.rfind("4 consecutive valve requests missing or rejected at t=", 0), 0u)
      << out.mode_reason;
  EXPECT_TRUE(out.fault_reason.empty());  // HOLD is not latched
  for (int i = 0; i < 20; ++i) {          // requests are back: still holding
    out = s.sample(4.0);
    ASSERT_EQ(out.mode, Mode::kHold);
    ASSERT_EQ(out.u_ma, 0.0);
  }
  out = s.command(CommandKind::kStart, 4.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.u_ma, 4.0);
}

TEST(SupervisorScenario, MissesPastToleranceHoldThePositionWhenConfigured) {
  config::SupervisorConfig c = miss_config(1, 100, config::MissPolicy::FAULT);
  c.set_safe_state(config::SupervisorConfig::POSITION_HOLD);
  SupervisorScript s(c);
  s.plant.x1 = -0.05;
  s.bring_up(4.0);
  s.sample();                   // held
  auto out = s.sample();        // safe: hold -0.05 m
  EXPECT_EQ(out.source, CommandSource::kPositionHold);
  EXPECT_EQ(out.u_ma, 0.0);
  s.plant.x1 = -0.04;           // 10 mm too far out: pull back
  out = s.sample();
  EXPECT_NEAR(out.u_ma, -1.5, 1e-12);
  EXPECT_EQ(out.mode, Mode::kRunning);
}

TEST(SupervisorScenario, LostMeasurementFaultsWithValveNullEvenInPositionHold) {
  SupervisorScript s(position_hold_config());
  s.bring_up(1.0);
  const double t_valid = s.t() - kSampleTime;
  s.plant.x1 = kNaN;  // the sensor breaks: samples are rejected, the old one ages
  SupervisorOutput out;
  int samples = 0;
  do {
    out = s.sample(1.0);
    ++samples;
  } while (out.mode == Mode::kRunning && samples < 100);
  EXPECT_EQ(out.mode, Mode::kFault);
  EXPECT_GT(s.last.t - t_valid, 0.005);                    // after the 5 ms timeout
  EXPECT_LE(s.last.t - t_valid, 0.005 + kSampleTime + 1e-9);  // and not later
  EXPECT_EQ(out.u_ma, 0.0);
  EXPECT_EQ(out.source, CommandSource::kSafeNull);  // nothing to hold a position with
  EXPECT_EQ(out.fault_reason.rfind("plant measurement lost at t=", 0), 0u) << out.fault_reason;
  EXPECT_EQ(out.counters.measurements_non_finite, static_cast<std::uint64_t>(samples));
  // Reset without a measurement goes back to INIT, not STANDBY.
  out = s.command(CommandKind::kReset);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.mode, Mode::kInit);
  s.plant.x1 = 0.0;
  EXPECT_EQ(s.sample().mode, Mode::kStandby);
}

// A double integrator x'' = b*u, driven at full current toward the end stop by
// a bad reference, from full speed: the soft limit brakes it inside the stroke.
struct DoubleIntegratorRun {
  double max_x = -1.0;
  double min_x = 1.0;
  double final_v = 0.0;
  SupervisorOutput last;
};

DoubleIntegratorRun drive_double_integrator(double b, double u_request, double x0, double v0) {
  SupervisorScript s;
  s.sup.force_running("narc");
  double x = x0, v = v0;
  constexpr int kSubsteps = 10;
  constexpr double kH = kSampleTime / kSubsteps;
  DoubleIntegratorRun run;
  for (int k = 0; k < 3000; ++k) {
    s.plant.x1 = x;
    s.plant.x2 = v;
    const auto out = s.sample(u_request);
    const double a = b * out.u_ma;  // zero-order hold over the sample
    for (int i = 0; i < kSubsteps; ++i) {
      x += v * kH + 0.5 * a * kH * kH;
      v += a * kH;
      run.max_x = std::max(run.max_x, x);
      run.min_x = std::min(run.min_x, x);
    }
    run.last = out;
  }
  run.final_v = v;
  return run;
}

TEST(SupervisorScenario, SoftStrokeLimitStopsADoubleIntegratorInsideTheStroke) {
  // b = 2 m/s^2 per mA: the default 5 mA braking current gives exactly the
  // configured conservative 10 m/s^2; full current accelerates at 20 m/s^2.
  const auto up = drive_double_integrator(2.0, 10.0, 0.1, 0.3);
  EXPECT_LE(up.max_x, 0.24);   // the soft limit, inside the 0.25 m end stop
  EXPECT_GT(up.max_x, 0.235);  // and it got there
  EXPECT_NEAR(up.final_v, 0.0, 1e-9);  // parked: nothing pushes it out, nothing chatters
  EXPECT_EQ(up.last.u_ma, 0.0);
  EXPECT_GT(up.last.counters.stroke_limited, 0u);
  EXPECT_EQ(up.last.mode, Mode::kRunning);

  const auto down = drive_double_integrator(2.0, -10.0, -0.1, -0.3);
  EXPECT_GE(down.min_x, -0.24);
  EXPECT_LT(down.min_x, -0.235);
  EXPECT_NEAR(down.final_v, 0.0, 1e-9);

  // A plant that brakes harder than assumed stops earlier, still inside.
  const auto stiff = drive_double_integrator(5.0, 10.0, 0.0, 0.3);
  EXPECT_LE(stiff.max_x, 0.24);
}

// The guarantee rests on braking_deceleration_m_per_s2 being conservative: a
// plant that brakes at half of it overshoots the soft limit.
TEST(SupervisorScenario, SoftStrokeLimitNeedsAConservativeBrakingDeceleration) {
  const auto weak = drive_double_integrator(1.0, 10.0, 0.1, 0.3);
  EXPECT_GT(weak.max_x, 0.25);
}

TEST(SupervisorScenario, PressureLimitStopsFeedingAnOverPressuredChamber) {
  SupervisorScript s;
  s.bring_up(0.0);
  s.plant.p1 = 9.7e6;
  auto out = s.sample(5.0);
  EXPECT_EQ(out.u_ma, 0.0);
  EXPECT_TRUE(out.limited);
  EXPECT_EQ(out.counters.pressure_limited, 1u);
  EXPECT_EQ(s.sample(-5.0).u_ma, -5.0);  // relieving chamber 1 is allowed
  s.plant.p1 = test::kNominalP1;
  s.plant.p2 = 9.7e6;
  EXPECT_EQ(s.sample(-5.0).u_ma, 0.0);
  EXPECT_EQ(s.sample(5.0).u_ma, 5.0);
}

TEST(SupervisorScenario, SwitchWhileRunningOnlyRecordsTheLaw) {
  SupervisorScript s;
  s.bring_up(3.0);
  auto out = s.command(CommandKind::kSwitchLaw, 3.0, "drc");
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason, "active law: drc (the controller initialises it from the current state)");
  EXPECT_EQ(out.active_law, "drc");
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.u_ma, 3.0);  // the request of that sample still passes
  out = s.command(CommandKind::kSwitchLaw, 3.0, "mpc");
  EXPECT_FALSE(out.ack->accepted);
  EXPECT_EQ(out.active_law, "drc");
  EXPECT_EQ(out.u_ma, 3.0);
}

TEST(SupervisorScenario, ForceRunningStartsWithoutCommands) {
  SupervisorScript s;
  EXPECT_THROW(s.sup.force_running("lqr"), std::invalid_argument);
  s.sup.force_running("pid");
  EXPECT_EQ(s.sup.mode(), Mode::kRunning);
  const auto out = s.sample(-7.25);
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.active_law, "pid");
  EXPECT_EQ(out.u_ma, -7.25);
  EXPECT_THROW(s.sup.force_running("pid"), std::logic_error);
}

// A supervisor that joins a running loop (restarted after a crash) has its
// first sample at t = 12.345 s: auto-run leaves it in STANDBY, and however
// many valid requests arrive, none reaches the valve before arm and start.
TEST(SupervisorScenario, AutoRunAfterJoiningARunningLoopNeverDrivesTheValveUntilArmAndStart) {
  SupervisorScript s;
  s.k = 12345;
  const RunJoin join{s.t(), 0.1};
  EXPECT_THROW(s.sup.auto_run("lqr", join), std::invalid_argument);
  EXPECT_THROW(s.sup.auto_run("pid", RunJoin{kNaN, 0.1}), std::invalid_argument);
  EXPECT_EQ(s.sup.auto_run("pid", join), Mode::kStandby);
  for (int i = 0; i < 500; ++i) {
    const auto out = s.sample(5.0);
    ASSERT_EQ(out.mode, Mode::kStandby);
    ASSERT_EQ(out.u_ma, 0.0);
    ASSERT_EQ(out.source, CommandSource::kIdle);
    ASSERT_EQ(out.mode_reason, "joined a running loop at t=12.345 s; arm and start with ehsctl");
  }
  EXPECT_THROW(s.sup.auto_run("pid", join), std::logic_error);  // decided once
  auto out = s.command(CommandKind::kArm, 5.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.u_ma, 0.0);
  out = s.command(CommandKind::kStart, 5.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.u_ma, 5.0);
  EXPECT_EQ(out.source, CommandSource::kRequest);
}

// Seen from its start, auto_run is force_running: the same outputs bit for
// bit (the lockstep rig's equality with ehs-sim rests on it).
TEST(SupervisorScenario, AutoRunFromTheStartEqualsForceRunning) {
  SupervisorScript forced;
  SupervisorScript automatic;
  forced.sup.force_running("narc");
  EXPECT_EQ(automatic.sup.auto_run("narc", RunJoin{0.0, 0.1}), Mode::kRunning);
  for (int i = 0; i < 1000; ++i) {
    const double u = 12.0 * std::sin(0.01 * i);
    const auto a = forced.sample(u);
    const auto b = automatic.sample(u);
    ASSERT_EQ(a.u_ma, b.u_ma) << i;
    ASSERT_EQ(a.source, b.source) << i;
    ASSERT_EQ(a.mode, b.mode) << i;
  }
}

TEST(SupervisorScenario, EmergencyStopNullsTheValveAndLatches) {
  SupervisorScript s(position_hold_config());
  s.bring_up(6.0);
  const std::uint64_t id = s.next_id;
  const std::string at = time_text(s.t());
  auto out = s.command(CommandKind::kEstop, 6.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.mode, Mode::kEstop);
  EXPECT_EQ(out.u_ma, 0.0);  // null, not the position hold
  EXPECT_EQ(out.source, CommandSource::kSafeNull);
  EXPECT_EQ(out.fault_reason, "emergency stop (request " + std::to_string(id) + ") at " + at);
  out = s.command(CommandKind::kStart, 6.0);
  EXPECT_FALSE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason, "cannot start: emergency stop latched (emergency stop (request " +
                                 std::to_string(id) + ") at " + at + "); reset first");
  EXPECT_EQ(s.command(CommandKind::kReset, 6.0).mode, Mode::kStandby);
}

TEST(SupervisorScenario, StartWithoutRequestsIsRefusedWithTheReason) {
  SupervisorScript s;
  s.sample();
  s.command(CommandKind::kArm, std::nullopt);
  const std::string at = time_text(s.t());
  const auto out = s.command(CommandKind::kStart, std::nullopt);
  EXPECT_FALSE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason, "cannot start: no valid valve request within 1500 us of " + at +
                                 " (none received yet); check that the controller is running "
                                 "and publishing valve requests");
  EXPECT_EQ(out.mode, Mode::kArmed);
}

TEST(SupervisorScenario, StopFromRunningNullsTheValveAtOnce) {
  SupervisorScript s;
  s.bring_up(8.0);
  const auto out = s.command(CommandKind::kStop, 8.0);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.mode, Mode::kStandby);
  EXPECT_EQ(out.u_ma, 0.0);
}

TEST(SupervisorScenario, HoldCommandEntersTheSafeStateAndStartResumes) {
  SupervisorScript s(position_hold_config());
  s.plant.x1 = 0.02;
  s.bring_up(8.0);
  auto out = s.command(CommandKind::kHold, 8.0);
  EXPECT_EQ(out.mode, Mode::kHold);
  EXPECT_EQ(out.source, CommandSource::kPositionHold);
  EXPECT_EQ(out.u_ma, 0.0);
  s.plant.x1 = 0.03;
  EXPECT_NEAR(s.sample(8.0).u_ma, -1.5, 1e-12);
  out = s.command(CommandKind::kStart, 8.0);
  EXPECT_EQ(out.mode, Mode::kRunning);
  EXPECT_EQ(out.u_ma, 8.0);
}

TEST(SupervisorScenario, SlewRateLimitWhenEnabled) {
  config::SupervisorConfig c;
  c.mutable_slew_rate()->set_enabled(true);
  c.mutable_slew_rate()->set_max_rate_ma_per_s(1000.0);  // 1 mA per sample
  SupervisorScript s(c);
  auto out = s.bring_up(5.0);
  EXPECT_NEAR(out.u_ma, 1.0, 1e-12);  // from the 0 mA of ARMED
  EXPECT_NEAR(s.sample(5.0).u_ma, 2.0, 1e-12);
  EXPECT_NEAR(s.sample(5.0).u_ma, 3.0, 1e-12);
  out = s.sample(2.5);
  EXPECT_NEAR(out.u_ma, 2.5, 1e-12);
  EXPECT_EQ(out.counters.slew_limited, 3u);
  // Stop is immediate: the limit only slows requests.
  EXPECT_EQ(s.command(CommandKind::kStop, 2.5).u_ma, 0.0);
}

// The in-process simulator and the distributed rig must agree bit for bit: with
// the default config the output is saturate(request), a function of the inputs.
TEST(SupervisorScenario, DefaultConfigLeavesANominalRunUntouchedExceptSaturation) {
  SupervisorScript a, b;
  a.sup.force_running("narc");
  b.sup.force_running("narc");
  for (int k = 0; k < 20000; ++k) {  // 20 s of the nominal 50 mm, 0.1 Hz sine
    const double w = 2.0 * kPi * 0.1;
    const double t = k * kSampleTime;
    for (SupervisorScript* s : {&a, &b}) {
      s->plant.x1 = 0.05 * std::sin(w * t);
      s->plant.x2 = 0.05 * w * std::cos(w * t);
      s->plant.p1 = test::kNominalP1 + 1e6 * std::sin(3.0 * t);
      s->plant.p2 = test::kNominalP2 - 1e6 * std::sin(3.0 * t);
    }
    const double u = 11.0 * std::sin(1.7 * t) * std::cos(23.0 * t);  // saturates at times
    const auto oa = a.sample(u);
    const auto ob = b.sample(u);
    ASSERT_EQ(oa.u_ma, std::clamp(u, -10.0, 10.0));
    ASSERT_EQ(oa.u_ma, ob.u_ma);
    ASSERT_EQ(oa.source, CommandSource::kRequest);
  }
  EXPECT_EQ(a.last.counters.stroke_limited, 0u);
  EXPECT_EQ(a.last.counters.pressure_limited, 0u);
  EXPECT_EQ(a.last.counters.slew_limited, 0u);
  EXPECT_GT(a.last.counters.saturated, 0u);
}

TEST(SupervisorScenario, TimeMustBeFiniteAndNeverGoBack) {
  SupervisorScript s;
  s.sample();
  SupervisorInput in;
  in.t = kNaN;
  EXPECT_THROW(s.sup.step(in), std::invalid_argument);
  in.t = -1.0;
  EXPECT_THROW(s.sup.step(in), std::invalid_argument);
}

}  // namespace
}  // namespace ehs::supervisor
