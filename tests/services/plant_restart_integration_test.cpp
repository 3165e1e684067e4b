// Issue 11, finding 3: a restarted plant rejoins without restarting the rig.
// The real executables over Fast DDS (UDP, as loop_watchdog_integration_test.cpp:
// a process killed holding a Fast DDS 2.9 shared-memory port lock makes its
// peers abort). A running rig's ehs-plant is SIGKILLed: FAULT "plant lost" is
// latched. A new ehs-plant with the same arguments (a new run id, seq 0
// again) pairs once the old writer is gone; until the operator's `ehsctl
// reset`, `arm`, `start` its samples are answered in the safe state (FAULT
// stays latched), after them the loop tracks again on the new plant: its
// trace shows the requests applied and the tracking error bounded.
// Domain 218 (the tests run serially: they share it).
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "controller/reference_generator.h"
#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "status_watch.h"
#include "services/app/trace_files.h"
#include "services/topics/command_source.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

constexpr const char* kDomain = "218";
constexpr int kDomainId = 218;
// Plant time the first plant runs before the kill, and the new one runs
// after `start` (s).
constexpr double kFirstRunS = 2.0;
constexpr double kRunningAgainS = 4.0;
// Tracking judged over the last kJudgedS of the new run: |x1 - xd| at most
// kErrorBoundM (10 % of the 0.05 m reference amplitude; the transient after
// `start` from rest has settled by then).
constexpr double kJudgedS = 1.0;
constexpr double kErrorBoundM = 0.005;
// Of the samples after start (past the first 0.1 s), at least this share
// applies a controller request (fresh, or held by the plant over a late one),
// and at least kFreshShare a fresh one (real time at load 12 on 2 cores: 79 %).
constexpr double kAppliedShare = 0.95;
constexpr double kFreshShare = 0.5;
constexpr std::uint32_t kLostPeriods = 1000;

void kill_restart_and_rejoin(const char* clock) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const bool real_time = std::string(clock) == "REAL_TIME";
  // As loop_watchdog_integration_test.cpp: on a loaded host the miss policy
  // and the controller's lease must not fault the run, nor the plant null its
  // valve after a few late commands (not this test's subject).
  const std::string rig_text = std::string("clock: ") + clock + "\ntransport: UDP\n" +
                               (real_time ? "timing { liveliness_lease_s: 5 max_held_commands: 1000 }\n" : "");
  const std::string rig = dir + "/rig.pbtxt";
  ts::write_text(rig, rig_text);
  config::Scenario scen = config::load_scenario("condition1_nominal.pbtxt");
  scen.set_duration_s(600.0);
  if (real_time) {
    // A loaded host pauses a real-time plant for 50-100 ms now and then: with
    // the default 50 T that is "plant lost" before the kill. The reaction time
    // is loop_watchdog_integration_test.cpp's subject; here 1 s.
    ts::set_lost_periods(scen, kLostPeriods);
    ts::never_escalate_misses(scen);
  }
  const ts::StatusWatch watch(rig_text, kDomainId, "plant-restart-test");
  ts::HandStartedRig services(dir, ts::write_scenario(dir, scen), rig, kDomain);
  services.start_all({{ts::kPlantService, {"--trace-out", dir + "/plant.csv"}}});
  auto logs = [&] { return services.logs(); };
  // `start` needs a fresh valid request in the step that handles it; a loaded
  // real-time host may have none at that moment ("no valid valve request
  // within 1500 us"): the operator tries again, and so does this test.
  auto ctl = [&](const char* command) {
    ts::Output o;
    for (int attempt = 0; attempt < 5; ++attempt) {
      o = ts::run({EHSCTL_BIN, "--domain", kDomain, "--rig", rig, command},
                  dir + "/ehsctl_" + command + ".log", 30);
      if (o.exit_code == 0 || o.text.find("no valid valve request") == std::string::npos) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    EXPECT_EQ(o.exit_code, 0) << command << ": " << o.text;
  };

  ASSERT_TRUE(watch.wait(60, [](const msg::SupervisorStatus& s) {
    return s.mode() == msg::MODE_RUNNING && s.last_sample_time_s() > kFirstRunS;
  })) << watch.describe() << "\n" << logs();

  services.kill(ts::kPlantService);
  ASSERT_TRUE(watch.wait(10, [](const msg::SupervisorStatus& s) {
    return s.mode() == msg::MODE_FAULT;
  })) << watch.describe() << "\n" << logs();
  EXPECT_EQ(watch.last()->fault_reason().to_string().rfind("plant lost", 0), 0u)
      << watch.describe();
  const std::uint64_t forwarded_at_fault = watch.last()->commands_forwarded();

  // The same plant again: same arguments (its trace file is its own).
  services.start(ts::kPlantService, {"--trace-out", dir + "/plant2.csv"});
  // The new run goes on (seq from 0 again), answered safe: FAULT stays latched.
  ASSERT_TRUE(watch.wait(30, [](const msg::SupervisorStatus& s) {
    return s.last_sample_time_s() > 0.5 && s.last_sample_time_s() < kFirstRunS;
  })) << "the new plant's run never reached the supervisor: " << watch.describe() << "\n"
      << logs();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const msg::SupervisorStatus before_reset = *watch.last();
  EXPECT_EQ(before_reset.mode(), msg::MODE_FAULT) << ts::StatusWatch::describe_status(before_reset);
  EXPECT_TRUE(before_reset.safe_state()) << ts::StatusWatch::describe_status(before_reset);
  EXPECT_EQ(before_reset.commands_forwarded(), forwarded_at_fault) << "a request reached the valve";

  ctl("reset");
  ctl("arm");
  ctl("start");
  ASSERT_TRUE(watch.wait(10, [](const msg::SupervisorStatus& s) {
    return s.mode() == msg::MODE_RUNNING;
  })) << watch.describe() << "\n" << logs();
  const double t_start = watch.last()->last_sample_time_s();
  ASSERT_TRUE(watch.wait(60, [&](const msg::SupervisorStatus& s) {
    return s.last_sample_time_s() > t_start + kRunningAgainS;
  })) << watch.describe() << "\n" << logs();
  const msg::SupervisorStatus running = *watch.last();
  EXPECT_EQ(running.mode(), msg::MODE_RUNNING) << ts::StatusWatch::describe_status(running);
  EXPECT_FALSE(running.safe_state()) << ts::StatusWatch::describe_status(running);
  services.stop_all();

  const std::vector<PlantTraceRow> trace = read_plant_trace(dir + "/plant2.csv");
  ASSERT_GT(trace.size(), before_reset.last_sample_seq()) << logs();
  // Before reset: nothing but the safe state reached the new plant.
  for (std::size_t k = 0; k <= before_reset.last_sample_seq(); ++k) {
    ASSERT_FALSE(is_request_source(trace[k].source)) << k;
    ASSERT_EQ(trace[k].u_applied_ma, 0.0) << k;
  }
  // After start: the controller's requests applied, the tracking error bounded.
  const control::ReferenceGenerator reference(scen.reference());
  std::size_t after_start = 0;
  std::size_t applied = 0;
  std::size_t fresh = 0;
  std::size_t judged = 0;
  double max_error = 0.0;
  const double t_end = trace.back().t;
  for (const PlantTraceRow& r : trace) {
    if (r.t < t_start + 0.1) continue;
    ++after_start;
    if (is_request_source(r.source)) {
      ++applied;
      if (r.fresh) ++fresh;
    }
    if (r.t >= t_end - kJudgedS) {
      ++judged;
      max_error = std::max(max_error, std::fabs(r.truth.x1 - reference.at(r.t).xd));
    }
  }
  std::printf("%s: new plant's samples 0..%llu safe before reset; started at t=%.3f s, %zu of "
              "%zu samples after it commanded (%zu fresh), max |x1 - xd| over the last %.1f s (%zu "
              "samples) %.2f um\n",
              clock, static_cast<unsigned long long>(before_reset.last_sample_seq()), t_start,
              applied, after_start, fresh, kJudgedS, judged, max_error * 1e6);
  ASSERT_GT(after_start, 0u);
  ASSERT_GT(judged, 0u);
  EXPECT_GE(static_cast<double>(applied), kAppliedShare * static_cast<double>(after_start));
  EXPECT_GE(static_cast<double>(fresh), kFreshShare * static_cast<double>(after_start));
  EXPECT_LE(max_error, kErrorBoundM);
}

TEST(PlantRestartIntegration, RealTimeRestartedPlantIsSafeUntilResetArmStartThenTracks) {
  kill_restart_and_rejoin("REAL_TIME");
}

TEST(PlantRestartIntegration, LockstepRestartedPlantIsSafeUntilResetArmStartThenTracks) {
  kill_restart_and_rejoin("LOCKSTEP");
}

}  // namespace
}  // namespace ehs::services
