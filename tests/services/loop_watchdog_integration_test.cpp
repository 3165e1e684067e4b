// Issue 11, finding 3: a dead plant or filter is a FAULT on the wall clock.
// The real executables over Fast DDS (UDP: a process killed while it holds a
// Fast DDS 2.9 shared-memory port lock makes its peers abort), started by hand
// (hand_started_rig.h); the plant or the filter is SIGKILLed in a
// running lockstep and real-time rig, and a participant of this test times the
// first FAULT status from the kill on its own wall clock: within 20 ms in real
// time, within lockstep_stall_timeout_s (0.5 s) + 20 ms in lockstep, with
// the right cause ("plant lost", "filter lost", never the valve requests), and
// `ehsctl start` is refused naming it. The control: before the kill the same
// run saw no fault at all. Domain 231 (the tests run serially: wall timing).
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "status_watch.h"
#include "services/timing/wall_clock.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

constexpr const char* kDomain = "231";
constexpr int kDomainId = 231;
constexpr std::int64_t kReactionBoundNs = 20'000'000;
// Lockstep: the watchdog waits the default lockstep_stall_timeout_s first.
constexpr std::int64_t kLockstepStallNs = 500'000'000;

enum class Victim { kPlant, kFilter };

void kill_and_time(const char* clock, Victim victim) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const bool real_time = std::string(clock) == "REAL_TIME";
  // Real time on a loaded host: requests that miss their period, or a
  // controller's liveliness that lapses, must not fault the run before the
  // kill (that is the miss policy's and the lease's test, not this one), so
  // here the misses never escalate and the lease is long.
  const std::string rig_text = std::string("clock: ") + clock + "\ntransport: UDP\n" +
                               (real_time ? "timing { liveliness_lease_s: 5 }\n" : "");
  const std::string rig = dir + "/rig.pbtxt";
  ts::write_text(rig, rig_text);
  config::Scenario scen = config::load_scenario("condition1_nominal.pbtxt");
  scen.set_duration_s(600.0);
  // The tight watchdog of a real-time host (10 T: FAULT within 20 ms); the
  // default is 50 T, for hosts without real-time scheduling.
  ts::set_lost_periods(scen, 10);
  if (real_time) ts::never_escalate_misses(scen);
  const ts::StatusWatch watch(rig_text, kDomainId, "loop-watchdog-test");
  ts::HandStartedRig services(dir, ts::write_scenario(dir, scen), rig, kDomain);
  services.start_all();

  // Running, well into the run (0.5 s of plant time), and no fault so far:
  // the control case, the same run before anything is killed.
  const bool running = watch.wait(60, [](const msg::SupervisorStatus& s) {
    return s.mode() == msg::MODE_RUNNING && s.last_sample_time_s() > 0.5;
  });
  if (!running || watch.fault_ns()) {
    services.stop_all();
    FAIL() << "not running without a fault before the kill; fault: " << watch.fault_reason()
           << "\n" << services.logs();
  }
  EXPECT_FALSE(watch.last()->safe_state());

  ChildProcess& dead =
      services.process(victim == Victim::kPlant ? ts::kPlantService : ts::kFilterService);
  const std::int64_t kill_ns = wall_clock_ns();
  ::kill(dead.pid(), SIGKILL);
  const bool faulted =
      watch.wait(5, [&](const msg::SupervisorStatus&) { return watch.fault_ns().has_value(); });
  const std::string reason = watch.fault_reason();
  if (!faulted) {
    services.stop_all();
    FAIL() << "no FAULT within 5 s of the kill; last status " << watch.describe() << "\n"
           << services.logs();
  }
  const std::int64_t reaction = *watch.fault_ns() - kill_ns;
  std::printf("%s, %s killed: FAULT %.1f ms later: %s\n", clock,
              victim == Victim::kPlant ? "plant" : "filter", static_cast<double>(reaction) * 1e-6,
              reason.c_str());
  const std::int64_t bound_ns = (real_time ? 0 : kLockstepStallNs) + kReactionBoundNs;
  if (!real_time) {
    // (the bound runs from the last answer, just before the kill)
    EXPECT_GE(reaction, kLockstepStallNs - kReactionBoundNs) << "lockstep waits the stall bound";
  }
  EXPECT_LE(reaction, bound_ns) << "FAULT " << static_cast<double>(reaction) * 1e-6 << " ms after the kill";
  const std::string cause = victim == Victim::kPlant ? "plant lost: no sensor sample for "
                                                     : "filter lost: no filtered state for ";
  EXPECT_EQ(reason.rfind(cause, 0), 0u) << reason;
  EXPECT_EQ(reason.find("valve request"), std::string::npos) << reason;
  EXPECT_EQ(reason.find("controller"), std::string::npos) << reason;

  // start is refused with that cause (FAULT is latched).
  const ts::Output start = ts::run({EHSCTL_BIN, "--domain", kDomain, "--rig", rig, "start"},
                                   dir + "/ehsctl.log", 30);
  EXPECT_NE(start.exit_code, 0) << start.text;
  EXPECT_NE(start.text.find(victim == Victim::kPlant ? "plant lost" : "filter lost"),
            std::string::npos)
      << start.text;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  services.stop_all();
  const std::string sup_log = services.log(ts::kSupervisorService);
  EXPECT_NE(sup_log.find(std::string("safe state: ") + (victim == Victim::kPlant ? "plant lost"
                                                                                 : "filter lost")),
            std::string::npos)
      << sup_log;
}

TEST(LoopWatchdogIntegration, LockstepPlantKilledIsPlantLostAfterTheStallBound) {
  kill_and_time("LOCKSTEP", Victim::kPlant);
}

TEST(LoopWatchdogIntegration, LockstepFilterKilledIsFilterLostAfterTheStallBound) {
  kill_and_time("LOCKSTEP", Victim::kFilter);
}

TEST(LoopWatchdogIntegration, RealTimePlantKilledIsPlantLostWithin20Ms) {
  kill_and_time("REAL_TIME", Victim::kPlant);
}

TEST(LoopWatchdogIntegration, RealTimeFilterKilledIsFilterLostWithin20Ms) {
  kill_and_time("REAL_TIME", Victim::kFilter);
}

}  // namespace
}  // namespace ehs::services
