// The four nodes of the rig wired on the in-memory bus: the whole distributed
// loop in one process, without DDS. Lockstep must equal ehs-sim bit for bit;
// faults (lost samples, a late joiner, a dead or stalled controller, lost
// commands in real time) must end where the design says.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "node_test_support.h"

#include "config/config_loader.h"
#include "services/nodes/controller_node.h"
#include "services/nodes/filter_node.h"
#include "services/nodes/loop_settings.h"
#include "services/nodes/plant_node.h"
#include "services/nodes/supervisor_node.h"
#include "services/pubsub/in_memory_bus.h"
#include "services/topics/topic_names.h"
#include "sim/closed_loop.h"

namespace ehs::services {
namespace {

constexpr std::int64_t kMs = 1'000'000;

config::Scenario scenario_for(const char* file, bool noisy, double duration_s) {
  config::Scenario s = config::load_scenario(file);
  config::apply_gains_preset(config::gains_preset_file("stable"), &s);
  s.mutable_sensor()->set_noise_enabled(noisy);
  s.set_duration_s(duration_s);
  return s;
}

// The rig on one bus. Handlers can be cut to simulate a dead process.
struct Rig : testing_support::LoopNodes {
  Rig(const config::Scenario& scenario, const config::RigConfig& rig_config, const char* law,
      bool controller_joins = true)
      : LoopNodes(scenario, rig_config, law) {
    bus.subscribe<msg::SensorSample>(
        topics::kSensorSample, [this](const msg::SensorSample& m, std::int64_t now) {
          filter.on_sensor(m, now);
        });
    bus.subscribe<msg::SensorSample>(
        topics::kSensorSample, [this](const msg::SensorSample& m, std::int64_t now) {
          supervisor.on_sensor(m, now);
        });
    ReaderEvents request_events;
    request_events.on_liveliness = [this](const SampleOrigin& w, bool alive, std::int64_t now) {
      supervisor.on_request_liveliness(w, alive, now);
    };
    bus.subscribe<msg::ValveRequest>(
        topics::kValveRequest,
        [this](const msg::ValveRequest& m, std::int64_t now) {
          if (controller_dead) return;
          if (delayed_requests != nullptr) {
            delayed_requests->push_back(m);  // delivered by the test, later
          } else {
            supervisor.on_request(m, now);
          }
        },
        request_events);
    bus.subscribe<msg::ValveCommand>(
        topics::kValveCommand, [this](const msg::ValveCommand& m, std::int64_t now) {
          plant.on_command(m, now);
        });
    if (controller_joins) join_controller();
  }

  void join_controller() {
    bus.subscribe<msg::FilteredState>(
        topics::kFilteredState, [this](const msg::FilteredState& m, std::int64_t now) {
          if (!controller_dead) controller.on_filtered(m, now);
        });
  }

  bool controller_dead = false;
  std::vector<msg::ValveRequest>* delayed_requests = nullptr;
};

std::vector<run::LoopSample> reference_run(const config::Scenario& s, const char* law) {
  std::vector<run::LoopSample> out;
  sim::RunOptions options;
  options.on_sample = [&out](const run::LoopSample& x) { out.push_back(x); };
  sim::run_closed_loop(s, law, options);
  return out;
}

// Bit-for-bit comparison of the rig's traces with ehs-sim's samples.
void expect_identical(const std::vector<run::LoopSample>& want,
                      const std::vector<PlantTraceRow>& plant,
                      const std::vector<ControllerTraceRow>& ctrl) {
  ASSERT_EQ(plant.size(), want.size());
  ASSERT_EQ(ctrl.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    const run::LoopSample& w = want[k];
    ASSERT_EQ(plant[k].k, k);
    ASSERT_EQ(plant[k].t, w.t) << k;
    ASSERT_EQ(plant[k].truth.x1, w.truth.x1) << k;
    ASSERT_EQ(plant[k].truth.x2, w.truth.x2) << k;
    ASSERT_EQ(plant[k].truth.p1, w.truth.p1) << k;
    ASSERT_EQ(plant[k].truth.p2, w.truth.p2) << k;
    ASSERT_EQ(plant[k].truth.spool_ma, w.truth.spool_ma) << k;
    ASSERT_EQ(plant[k].sensor.x1, w.sensor.x1) << k;
    ASSERT_EQ(plant[k].sensor.p2, w.sensor.p2) << k;
    ASSERT_EQ(plant[k].u_applied_ma, w.u_applied_ma) << k;
    ASSERT_EQ(ctrl[k].k, k);
    ASSERT_EQ(ctrl[k].filtered.p1, w.filtered.p1) << k;
    ASSERT_EQ(ctrl[k].reference.xd, w.reference.xd) << k;
    ASSERT_EQ(ctrl[k].output.u_ma, w.control.u_ma) << k;
    ASSERT_EQ(ctrl[k].output.telemetry.z3, w.control.telemetry.z3) << k;
    ASSERT_EQ(ctrl[k].output.telemetry.theta, w.control.telemetry.theta) << k;
  }
}

config::RigConfig lockstep() { return config::RigConfig(); }
config::RigConfig real_time() {
  config::RigConfig r;
  r.set_clock(config::RigConfig::REAL_TIME);
  return r;
}

TEST(RigLoop, LockstepEqualsClosedLoopBitForBitForEveryLawAndCondition) {
  const char* files[] = {"condition1_nominal.pbtxt", "condition2_sudden_load.pbtxt",
                         "condition3_variation_load.pbtxt"};
  for (const char* file : files) {
    for (const char* law : {"pid", "drc", "narc"}) {
      SCOPED_TRACE(std::string(file) + " " + law);
      // 10.5 s covers the load step at 10 s; noise on, so the seeded sequence counts too.
      const config::Scenario s = scenario_for(file, true, 10.5);
      Rig rig(s, lockstep(), law);
      rig.plant.start(0);
      rig.bus.pump();
      ASSERT_TRUE(rig.plant.finished());
      expect_identical(reference_run(s, law), rig.plant.take_trace(), rig.controller.take_trace());
      EXPECT_FALSE(rig.supervisor.safe_state());
    }
  }
}

TEST(RigLoop, LockstepRecoversLostSamplesByResendWithoutChangingTheRun) {
  const config::Scenario s = scenario_for("condition2_sudden_load.pbtxt", true, 2.0);
  Rig rig(s, lockstep(), "narc");
  std::int64_t now = 0;
  rig.plant.start(now);
  int stalls = 0;
  const char* lossy[] = {topics::kSensorSample, topics::kFilteredState, topics::kValveRequest,
                         topics::kValveCommand};
  for (int i = 0; !rig.plant.finished(); ++i) {
    // Lose one sample on each loop topic in turn, every 97 deliveries.
    if (i % 97 == 0) rig.bus.drop_next(lossy[(i / 97) % 4], 1);
    if (rig.bus.pump(1) == 0) {
      ++stalls;
      now += rig.settings.resend_ns;
      rig.bus.set_now(now);
      rig.plant.poll(now);
    }
  }
  EXPECT_GT(stalls, 10);
  // The last step's time (ehs-plant's samples/s line ends there, not at its next poll).
  EXPECT_GT(now, 0);
  EXPECT_EQ(rig.plant.finished_ns(), now);
  expect_identical(reference_run(s, "narc"), rig.plant.take_trace(), rig.controller.take_trace());
}

TEST(RigLoop, LateJoiningControllerChangesNothing) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 1.0);
  Rig rig(s, lockstep(), "narc", /*controller_joins=*/false);
  rig.plant.start(0);
  rig.bus.pump();
  EXPECT_EQ(rig.plant.current_sample(), 0u);  // waiting for the chain
  for (int i = 1; i <= 3; ++i) {           // re-sends while nobody answers
    rig.bus.set_now(i * rig.settings.resend_ns);
    EXPECT_TRUE(rig.plant.poll(i * rig.settings.resend_ns));
    rig.bus.pump();
  }
  EXPECT_TRUE(rig.filter.received_any());
  EXPECT_FALSE(rig.controller.received_any());
  // The supervisor hears the sensors but its loop still waits for requests
  // (what keeps its start-up handshake watch on, service_loop.h).
  EXPECT_TRUE(rig.supervisor.received_any());
  EXPECT_FALSE(rig.supervisor.received_loop_inputs());
  rig.join_controller();
  rig.bus.set_now(4 * rig.settings.resend_ns);
  rig.plant.poll(4 * rig.settings.resend_ns);
  rig.bus.pump();
  ASSERT_TRUE(rig.plant.finished());
  EXPECT_TRUE(rig.supervisor.received_loop_inputs());
  expect_identical(reference_run(s, "narc"), rig.plant.take_trace(), rig.controller.take_trace());
}

TEST(RigLoop, DeadControllerDetectedByLivelinessNullsTheValveInLockstep) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 2.0);
  Rig rig(s, lockstep(), "narc");
  rig.plant.start(0);
  while (rig.plant.current_sample() < 1000) rig.bus.pump(1);
  rig.controller_dead = true;
  rig.bus.set_writer_alive(topics::kValveRequest, false);
  rig.bus.pump();
  ASSERT_TRUE(rig.plant.finished());  // the safe state keeps the lockstep loop moving
  EXPECT_TRUE(rig.supervisor.safe_state());
  EXPECT_NE(rig.supervisor.fault_reason().find("liveliness"), std::string::npos)
      << rig.supervisor.fault_reason();
  const auto trace = rig.plant.take_trace();
  std::size_t first_safe = trace.size();
  for (std::size_t k = 0; k < trace.size(); ++k) {
    if (trace[k].source == static_cast<std::uint32_t>(msg::COMMAND_SAFE_NULL)) {
      first_safe = std::min(first_safe, k);
      EXPECT_EQ(trace[k].u_applied_ma, 0.0) << k;
    }
  }
  // Within 5 samples of plant time of the kill (issue 4 target: 5 ms in lockstep).
  EXPECT_GE(first_safe, 1000u);
  EXPECT_LE(first_safe, 1005u);
  for (std::size_t k = first_safe; k < trace.size(); ++k) EXPECT_EQ(trace[k].u_applied_ma, 0.0);
}

TEST(RigLoop, StalledControllerDetectedByTheLockstepWatchdog) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 1.0);
  Rig rig(s, lockstep(), "narc");
  rig.plant.start(0);
  while (rig.plant.current_sample() < 300) rig.bus.pump(1);
  rig.controller_dead = true;  // alive but silent: no liveliness event
  rig.bus.pump();
  EXPECT_FALSE(rig.supervisor.safe_state());
  // The plant re-sends the pending sample meanwhile, as a live one does (a
  // plant that does not is the one lost, loop_watchdog.h).
  for (std::int64_t now = rig.settings.resend_ns; now <= rig.settings.stall_ns;
       now += rig.settings.resend_ns) {
    rig.bus.set_now(now);
    rig.plant.poll(now);
    rig.bus.pump();
    rig.supervisor.poll(now);
    ASSERT_FALSE(rig.supervisor.safe_state()) << now;
  }
  rig.supervisor.poll(rig.settings.stall_ns + 1);
  EXPECT_TRUE(rig.supervisor.safe_state());
  EXPECT_NE(rig.supervisor.fault_reason().find("stalled"), std::string::npos);
  rig.bus.pump();
  EXPECT_TRUE(rig.plant.finished());
}

TEST(RigLoop, RealTimeOnTimeEqualsLockstep) {
  const config::Scenario s = scenario_for("condition2_sudden_load.pbtxt", true, 1.0);
  Rig rig(s, real_time(), "narc");
  rig.plant.start(0);
  rig.bus.pump();
  ASSERT_TRUE(rig.plant.primed());
  for (std::uint64_t k = 1; !rig.plant.finished(); ++k) {
    const std::int64_t now = static_cast<std::int64_t>(k) * kMs;
    rig.bus.set_now(now);
    rig.plant.tick(k, now);
    rig.bus.pump();
  }
  expect_identical(reference_run(s, "narc"), rig.plant.take_trace(), rig.controller.take_trace());
  const msg::TimingStats st = rig.plant.stats(0, true);
  EXPECT_EQ(st.lost(), 0u);
  EXPECT_EQ(st.late(), 0u);
}

TEST(RigLoop, RealTimeHoldsLateCommandsCountsThemAndSkipsOverruns) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 1.0);
  Rig rig(s, real_time(), "narc");
  rig.plant.start(0);
  rig.bus.pump();
  std::uint64_t k = 1;
  std::int64_t now = 0;
  auto tick = [&](std::int64_t delay_ns) {
    now = static_cast<std::int64_t>(k) * kMs;
    rig.bus.set_now(now);
    rig.plant.tick(k, now);
    rig.bus.set_now(now + delay_ns);
    rig.bus.pump();
    ++k;
  };
  for (int i = 0; i < 100; ++i) tick(100'000);   // 100 us: on time
  tick(700'000);                                  // 0.7 ms: late
  tick(2'000'000);                                // 2 ms: too late, dropped
  rig.bus.drop_next(topics::kValveCommand, 1);
  tick(100'000);                                  // lost
  k += 3;                                         // an overrun of three periods
  tick(100'000);
  const msg::TimingStats st = rig.plant.stats(now, true);
  EXPECT_EQ(st.late(), 1u);
  // The supervisor drops the too-late request, so the plant never sees it.
  EXPECT_EQ(rig.supervisor.request_stats(now, true).too_late(), 1u);
  // Lost: the too-late one, the dropped one, and the three samples the overrun
  // skipped (never sent, so never answered; also counted as overruns).
  EXPECT_EQ(st.lost(), 5u);
  EXPECT_EQ(st.overruns(), 3u);
  const auto trace = rig.plant.take_trace();
  ASSERT_GE(trace.size(), 106u);
  EXPECT_TRUE(trace[100].fresh);
  EXPECT_FALSE(trace[102].fresh);   // its command came too late: held
  EXPECT_FALSE(trace[104].published);  // skipped by the overrun
  EXPECT_FALSE(rig.supervisor.safe_state());
}

TEST(RigLoop, RealTimeStaleControllerGoesSafeAndThePlantDriverNullsTheValve) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 1.0);
  Rig rig(s, real_time(), "narc");
  rig.plant.start(0);
  rig.bus.pump();
  std::uint64_t k = 1;
  for (; k <= 200; ++k) {
    rig.bus.set_now(static_cast<std::int64_t>(k) * kMs);
    rig.plant.tick(k, static_cast<std::int64_t>(k) * kMs);
    rig.bus.pump();
  }
  rig.controller_dead = true;
  for (; k <= 210; ++k) {
    rig.bus.set_now(static_cast<std::int64_t>(k) * kMs);
    rig.plant.tick(k, static_cast<std::int64_t>(k) * kMs);
    rig.bus.pump();
  }
  EXPECT_TRUE(rig.supervisor.safe_state());
  EXPECT_NE(rig.supervisor.fault_reason().find("stale"), std::string::npos);
  const auto trace = rig.plant.take_trace();
  // max_missed_requests = 3: held for at most three periods, then the null command.
  EXPECT_EQ(trace.back().u_applied_ma, 0.0);
  EXPECT_EQ(trace.back().source, static_cast<std::uint32_t>(msg::COMMAND_SAFE_NULL));
  EXPECT_NE(trace[199].u_applied_ma, 0.0);
}

// A loop slower than T: every request reaches the supervisor after the next
// sensor sample (the secure container rig on a slow host). With
// late_answer_periods each one still steps its own sample and reaches the
// plant one period late; without, every request is overtaken, the
// supervisor goes to its safe state and the plant's driver nulls the valve.
std::vector<PlantTraceRow> run_with_requests_one_period_late(std::uint32_t late_answer_periods,
                                                             bool* safe_state) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 1.0);
  config::RigConfig rc = real_time();
  rc.mutable_timing()->set_late_answer_periods(late_answer_periods);
  // As the container rig: 1.3 ms is late, not too late, for both.
  rc.mutable_timing()->set_late_threshold_s(0.005);
  rc.mutable_timing()->set_too_late_threshold_s(0.02);
  Rig rig(s, rc, "narc");
  std::vector<msg::ValveRequest> in_flight;
  rig.plant.start(0);
  rig.bus.pump();  // sample 0 primes the plant on time
  rig.delayed_requests = &in_flight;
  std::vector<msg::ValveRequest> previous;
  for (std::uint64_t k = 1; k <= 500; ++k) {
    const std::int64_t now = static_cast<std::int64_t>(k) * kMs;
    rig.bus.set_now(now);
    rig.plant.tick(k, now);
    rig.bus.pump();  // sensor k reaches the supervisor; request k leaves the controller
    rig.bus.set_now(now + 300'000);
    for (const msg::ValveRequest& m : previous) rig.supervisor.on_request(m, now + 300'000);
    rig.bus.pump();  // the command for k - 1 reaches the plant
    previous.swap(in_flight);
    in_flight.clear();
  }
  *safe_state = rig.supervisor.safe_state();
  return rig.plant.take_trace();
}

TEST(RigLoop, RealTimeLoopSlowerThanThePeriodRunsOnLateAnswersWithLateAnswerPeriods) {
  bool safe = true;
  const std::vector<PlantTraceRow> trace = run_with_requests_one_period_late(1, &safe);
  EXPECT_FALSE(safe);
  ASSERT_GE(trace.size(), 500u);
  for (std::size_t k = 10; k < 500; ++k) {
    ASSERT_EQ(trace[k].source, static_cast<std::uint32_t>(msg::COMMAND_FROM_REQUEST)) << k;
    ASSERT_FALSE(trace[k].fresh) << k;  // one period late, applied all the same
  }
  EXPECT_NE(trace[499].u_applied_ma, 0.0);
}

TEST(RigLoop, RealTimeLoopSlowerThanThePeriodGoesSafeWithoutLateAnswerPeriods) {
  bool safe = false;
  const std::vector<PlantTraceRow> trace = run_with_requests_one_period_late(0, &safe);
  EXPECT_TRUE(safe);
  ASSERT_GE(trace.size(), 500u);
  EXPECT_EQ(trace[499].source, static_cast<std::uint32_t>(msg::COMMAND_SAFE_NULL));
  EXPECT_EQ(trace[499].u_applied_ma, 0.0);
}

TEST(RigLoop, RealTimePlantNullsTheValveWhenTheSupervisorDies) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 1.0);
  Rig rig(s, real_time(), "narc");
  rig.plant.start(0);
  rig.bus.pump();
  for (std::uint64_t k = 1; k <= 100; ++k) {
    rig.plant.tick(k, static_cast<std::int64_t>(k) * kMs);
    rig.bus.pump();
  }
  rig.plant.on_command_liveliness(SampleOrigin{}, false, 100 * kMs);
  rig.plant.tick(101, 101 * kMs);
  const auto trace = rig.plant.take_trace();
  EXPECT_EQ(trace.back().u_applied_ma, 0.0);
}

TEST(RigLoop, NonFiniteRequestIsRejectedCountedAndTreatedAsMissing) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 1.0);
  const LoopSettings settings = make_loop_settings(s, lockstep());
  InMemoryBus bus;
  std::vector<msg::ValveCommand> commands;
  bus.subscribe<msg::ValveCommand>(topics::kValveCommand,
                                   [&](const msg::ValveCommand& c, std::int64_t) {
                                     commands.push_back(c);
                                   });
  SupervisorNode sup(s, settings, bus.publisher<msg::ValveCommand>(topics::kValveCommand),
                     bus.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus));
  // Issue 4: each request steps the supervisor/ library against its sensor
  // sample; NaN and |u| > 1.5 x limit are rejected (held, counted), above the
  // limit only saturated.
  auto sensor = [&](std::uint64_t k) {
    msg::SensorSample m;
    m.stamp().seq(k);
    m.stamp().sample_time_s(static_cast<double>(k) * settings.sample_time_s);
    m.p1(2e6);
    m.p2(2e6);
    sup.on_sensor(m, 0);
  };
  msg::ValveRequest r;
  sensor(0);
  r.u_ma(std::numeric_limits<double>::quiet_NaN());
  sup.on_request(r, 0);
  sensor(1);
  r.stamp().seq(1);
  r.stamp().sample_time_s(settings.sample_time_s);
  r.u_ma(25.0);  // beyond 1.5 x the 10 mA limit: a broken sender
  sup.on_request(r, 0);
  sensor(2);
  r.stamp().seq(2);
  r.stamp().sample_time_s(2 * settings.sample_time_s);
  r.u_ma(12.0);  // beyond the limit: saturated
  sup.on_request(r, 0);
  bus.pump();
  ASSERT_EQ(commands.size(), 3u);
  EXPECT_EQ(commands[0].u_ma(), 0.0);  // nothing valid to hold yet
  EXPECT_EQ(commands[1].u_ma(), 0.0);
  EXPECT_EQ(commands[2].u_ma(), s.supervisor().current_limit_ma());
  EXPECT_TRUE(commands[2].limited());
  EXPECT_EQ(sup.request_stats(0, false).rejected(), 1u);
}

}  // namespace
}  // namespace ehs::services

namespace ehs::services {
namespace {

// Issue 11, defence in depth: a command far beyond the valve's rated current
// (from a broken or foreign writer) is applied as the rated current; the
// trace records what the valve carried.
TEST(RigLoop, PlantClampsAnyCommandToTheRatedValveCurrent) {
  const config::Scenario s = scenario_for("condition1_nominal.pbtxt", false, 0.01);
  const LoopSettings settings = make_loop_settings(s, lockstep());
  InMemoryBus bus;
  PlantNode plant(s, settings, bus.publisher<msg::SensorSample>(topics::kSensorSample));
  plant.start(0);
  const double rated = s.plant().valve_rated_current_ma();
  for (std::uint64_t k = 0; k < 3; ++k) {
    msg::ValveCommand c;
    c.stamp().seq(k);
    c.stamp().sample_time_s(static_cast<double>(k) * s.sample_time_s());  // t_k = k T
    c.u_ma(k == 1 ? -1e6 : 50.0);
    plant.on_command(c, 0);
  }
  const auto trace = plant.take_trace();
  ASSERT_EQ(trace.size(), 3u);
  EXPECT_EQ(trace[0].u_applied_ma, rated);
  EXPECT_EQ(trace[1].u_applied_ma, -rated);
  EXPECT_EQ(trace[2].u_applied_ma, rated);
}

}  // namespace
}  // namespace ehs::services
