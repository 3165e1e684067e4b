// A restarted plant rejoins (issue 11, finding 3): ehs-filter and
// ehs-controller, not restarted themselves, see a new plant run (a new
// SampleStamp.run_id from seq 0) and start it as a fresh node would, as
// ehs-sim starts every run at t = 0: the filter's low-pass and every law's
// state (NARC's estimates, observer, disturbance estimate) from nominal. Their
// answers to the new run equal, bit for bit, those of nodes that never saw the
// old run. Without the run id the new run's seq 0 is stale and never answered.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "node_test_support.h"
#include "services/nodes/controller_node.h"
#include "services/nodes/filter_node.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/in_memory_bus.h"
#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"
#include "sim/closed_loop.h"

namespace ehs::services {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint64_t kOldRun = 11;
constexpr std::uint64_t kNewRun = 22;
constexpr std::size_t kOldSamples = 700;  // NARC well adapted by then
constexpr std::size_t kNewSamples = 300;

std::vector<run::LoopSample> closed_loop(const config::Scenario& s) {
  std::vector<run::LoopSample> out;
  sim::RunOptions options;
  options.on_sample = [&out](const run::LoopSample& x) { out.push_back(x); };
  sim::run_closed_loop(s, "narc", options);
  return out;
}

template <class T>
struct Captured {
  explicit Captured(InMemoryBus& bus, const char* topic) {
    bus.subscribe<T>(topic, [this](const T& m, std::int64_t) { got.push_back(m); });
  }
  std::vector<T> got;
};

// One node of each kind on its own bus; feed() hands it run `run` samples.
struct Relays {
  explicit Relays(const config::Scenario& s)
      : settings(make_loop_settings(s, config::RigConfig())),
        filter(s, settings, bus.publisher<msg::FilteredState>(topics::kFilteredState)),
        controller(s, settings, control::LawId::kNarc,
                   bus.publisher<msg::ValveRequest>(topics::kValveRequest)),
        filtered(bus, topics::kFilteredState),
        requests(bus, topics::kValveRequest) {}

  void feed(const std::vector<run::LoopSample>& run, std::size_t n, std::uint64_t run_id) {
    for (std::size_t k = 0; k < n; ++k) {
      now += kMs;
      msg::SensorSample m = to_msg(run[k].sensor, now, run_id);
      filter.on_sensor(m, now);
      bus.pump();
      msg::FilteredState f = to_msg(run[k].filtered, m.stamp());
      controller.on_filtered(f, now);
      bus.pump();
    }
  }

  InMemoryBus bus;
  LoopSettings settings;
  FilterNode filter;
  ControllerNode controller;
  Captured<msg::FilteredState> filtered;
  Captured<msg::ValveRequest> requests;
  std::int64_t now = 0;
};

TEST(PlantRestartRelays, ANewRunIsAnsweredAsByNodesThatNeverSawTheOldOne) {
  const config::Scenario s = testing_support::stable_condition1(1.0);
  const std::vector<run::LoopSample> run = closed_loop(s);
  ASSERT_GE(run.size(), kOldSamples);

  Relays restarted(s);
  restarted.feed(run, kOldSamples, kOldRun);
  restarted.filtered.got.clear();
  restarted.requests.got.clear();
  restarted.feed(run, kNewSamples, kNewRun);  // the new plant: seq 0 again

  Relays fresh(s);
  fresh.feed(run, kNewSamples, kNewRun);

  ASSERT_EQ(restarted.filtered.got.size(), kNewSamples) << "the new run was not filtered";
  ASSERT_EQ(restarted.requests.got.size(), kNewSamples) << "the new run was not controlled";
  ASSERT_EQ(fresh.requests.got.size(), kNewSamples);
  for (std::size_t k = 0; k < kNewSamples; ++k) {
    const msg::FilteredState& a = restarted.filtered.got[k];
    const msg::FilteredState& b = fresh.filtered.got[k];
    ASSERT_EQ(a.stamp().seq(), k);
    ASSERT_EQ(a.stamp().run_id(), kNewRun);  // copied downstream
    ASSERT_EQ(a.p1(), b.p1()) << k;
    ASSERT_EQ(a.p2(), b.p2()) << k;
    const msg::ValveRequest& ra = restarted.requests.got[k];
    const msg::ValveRequest& rb = fresh.requests.got[k];
    ASSERT_EQ(ra.stamp().run_id(), kNewRun);
    ASSERT_EQ(ra.u_ma(), rb.u_ma()) << k;
    ASSERT_EQ(ra.dhat(), rb.dhat()) << k;
    for (int i = 0; i < 9; ++i) ASSERT_EQ(ra.theta()[i], rb.theta()[i]) << k << " theta " << i;
  }
}

// The control: the same restart without a new run id (as before run ids):
// the new run's samples are stale (below the newest), never answered.
TEST(PlantRestartRelays, ControlWithTheOldRunIdTheNewRunIsStale) {
  const config::Scenario s = testing_support::stable_condition1(1.0);
  const std::vector<run::LoopSample> run = closed_loop(s);
  Relays restarted(s);
  restarted.feed(run, kOldSamples, kOldRun);
  restarted.requests.got.clear();
  restarted.feed(run, kNewSamples, kOldRun);
  EXPECT_TRUE(restarted.requests.got.empty());
}

// A scenario's scheduled switches belong to a run: a new run makes them
// again at its own samples (ehs-sim makes them in every run), as the
// supervisor does (RigSupervisorPlantRestart.TheScheduleStartsOverInANewRun),
// so the law the controller runs and the one the supervisor names stay one.
// Old run: narc, drc from sample 100, pid from 200; the new run starts with
// the law in force (pid) and is drc again from 100, pid from 200. Without the
// replay it stayed pid.
TEST(PlantRestartRelays, ANewRunMakesTheScheduledSwitchesAgain) {
  config::Scenario s = testing_support::stable_condition1(1.0);
  config::LawSwitch* to_drc = s.add_law_switch();
  to_drc->set_time_s(0.1);
  to_drc->set_law("drc");
  config::LawSwitch* to_pid = s.add_law_switch();
  to_pid->set_time_s(0.2);
  to_pid->set_law("pid");
  const std::vector<run::LoopSample> run = closed_loop(s);
  ASSERT_GE(run.size(), kOldSamples);
  Relays restarted(s);
  restarted.feed(run, kOldSamples, kOldRun);
  ASSERT_EQ(restarted.requests.got.back().law(), static_cast<std::uint32_t>(control::LawId::kPid));
  restarted.requests.got.clear();
  restarted.feed(run, kNewSamples, kNewRun);
  ASSERT_EQ(restarted.requests.got.size(), kNewSamples);
  auto law_at = [&](std::size_t k) {
    return static_cast<control::LawId>(restarted.requests.got[k].law());
  };
  EXPECT_EQ(law_at(0), control::LawId::kPid) << "the law in force stays";
  EXPECT_EQ(law_at(99), control::LawId::kPid);
  EXPECT_EQ(law_at(100), control::LawId::kDrc) << "the switch at 0.1 s, made again";
  EXPECT_EQ(law_at(199), control::LawId::kDrc);
  EXPECT_EQ(law_at(200), control::LawId::kPid);
  EXPECT_EQ(law_at(kNewSamples - 1), control::LawId::kPid);
}

}  // namespace
}  // namespace ehs::services
