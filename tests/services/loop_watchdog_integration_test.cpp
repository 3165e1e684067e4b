// Issue 11, finding 3: a dead plant or filter is a FAULT on the wall clock.
// The real executables over Fast DDS (UDP: a process killed while it holds a
// Fast DDS 2.9 shared-memory port lock makes its peers abort), started by hand
// as in rejoin_integration_test.cpp; the plant or the filter is SIGKILLed in a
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
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "integration_helpers.h"
#include "services/pubsub/dds_participant.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

constexpr const char* kDomain = "231";
constexpr std::int64_t kReactionBoundNs = 20'000'000;
// Lockstep: the watchdog waits the default lockstep_stall_timeout_s first.
constexpr std::int64_t kLockstepStallNs = 500'000'000;

// Every ehs/supervisor_status, as this test's participant receives it.
class StatusWatch {
 public:
  explicit StatusWatch(const std::string& rig_text) {
    config::RigConfig rig;
    google::protobuf::TextFormat::ParseFromString(rig_text, &rig);
    rig.set_domain_id(231);
    dds_ = std::make_unique<DdsParticipant>(rig, config::resolve_config_path("qos/ehs_qos.xml"),
                                            "loop-watchdog-test");
    sub_ = dds_->subscribe<msg::SupervisorStatus>(
        topics::kSupervisorStatus, TopicKind::kState,
        [this](const msg::SupervisorStatus& s, std::int64_t now) {
          std::lock_guard<std::mutex> lock(mu_);
          last_ = s;
          if (s.mode() == msg::MODE_FAULT && !fault_ns_) {
            fault_ns_ = now;
            fault_reason_ = s.fault_reason().to_string();
          }
        });
  }
  std::optional<msg::SupervisorStatus> last() const {
    std::lock_guard<std::mutex> lock(mu_);
    return last_;
  }
  std::optional<std::int64_t> fault_ns() const {
    std::lock_guard<std::mutex> lock(mu_);
    return fault_ns_;
  }
  std::string fault_reason() const {
    std::lock_guard<std::mutex> lock(mu_);
    return fault_reason_;
  }

 private:
  std::unique_ptr<DdsParticipant> dds_;
  std::unique_ptr<Subscription> sub_;
  mutable std::mutex mu_;
  std::optional<msg::SupervisorStatus> last_;
  std::optional<std::int64_t> fault_ns_;
  std::string fault_reason_;
};

template <class Pred>
bool wait_for(double timeout_s, Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return pred();
}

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
  scen.mutable_supervisor()->mutable_loop_watchdog()->set_plant_lost_periods(10);
  scen.mutable_supervisor()->mutable_loop_watchdog()->set_filter_lost_periods(10);
  if (real_time) {
    scen.mutable_supervisor()->mutable_miss_policy()->set_tolerated_misses(1'000'000);
    scen.mutable_supervisor()->mutable_miss_policy()->set_escalate_after_misses(1'000'001);
  }
  std::string scenario_text;
  google::protobuf::TextFormat::PrintToString(scen, &scenario_text);
  const std::string scenario = dir + "/scenario.pbtxt";
  ts::write_text(scenario, scenario_text);
  const std::vector<std::string> common = {"--scenario", scenario, "--gains", "stable",
                                           "--rig", rig, "--domain", kDomain};
  auto args = [&](const char* svc, const std::vector<std::string>& extra) {
    return ts::service_argv(svc, common, extra);
  };
  StatusWatch watch(rig_text);
  ChildProcess sup("ehs-supervisor", args("ehs-supervisor", {}), dir + "/sup.log");
  ChildProcess ctrl("ehs-controller", args("ehs-controller", {"--controller", "narc"}),
                    dir + "/ctrl.log");
  ChildProcess filter("ehs-filter", args("ehs-filter", {}), dir + "/filter.log");
  ChildProcess plant("ehs-plant", args("ehs-plant", {}), dir + "/plant.log");
  auto logs = [&] {
    return "supervisor:\n" + ts::read_text(dir + "/sup.log") + "plant:\n" +
           ts::read_text(dir + "/plant.log") + "filter:\n" + ts::read_text(dir + "/filter.log");
  };
  auto stop_all = [&] {
    for (ChildProcess* p : {&plant, &filter, &ctrl, &sup}) p->stop(std::chrono::milliseconds(3000));
  };

  // Running, well into the run (0.5 s of plant time), and no fault so far:
  // the control case, the same run before anything is killed.
  const bool running = wait_for(60, [&] {
    const auto s = watch.last();
    return s && s->mode() == msg::MODE_RUNNING && s->last_sample_time_s() > 0.5;
  });
  if (!running || watch.fault_ns()) {
    stop_all();
    FAIL() << "not running without a fault before the kill; fault: " << watch.fault_reason()
           << "\n" << logs();
  }
  EXPECT_FALSE(watch.last()->safe_state());

  ChildProcess& dead = victim == Victim::kPlant ? plant : filter;
  const std::int64_t kill_ns = wall_clock_ns();
  ::kill(dead.pid(), SIGKILL);
  const bool faulted = wait_for(5, [&] { return watch.fault_ns().has_value(); });
  const std::string reason = watch.fault_reason();
  if (!faulted) {
    stop_all();
    FAIL() << "no FAULT within 5 s of the kill; last status mode "
           << (watch.last() ? static_cast<int>(watch.last()->mode()) : -1) << ", reason '"
           << (watch.last() ? watch.last()->fault_reason().to_string() : "") << "'\n" << logs();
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
  stop_all();
  const std::string sup_log = ts::read_text(dir + "/sup.log");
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
