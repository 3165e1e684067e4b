// Rejoining a running loop, without DDS (issue 5):
//   - an auto-run supervisor that joins a loop already running (restarted
//     after a crash) comes up in STANDBY and no request reaches the plant
//     until arm and start (SupervisorNode on the in-memory bus);
//   - the cut-off timer that makes a service cut off the network leave so its
//     restart policy starts a fresh participant (CutOffTimer, CutOffWatch).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "services/app/cut_off.h"
#include "services/nodes/controller_node.h"
#include "services/nodes/filter_node.h"
#include "services/nodes/loop_settings.h"
#include "services/nodes/plant_node.h"
#include "services/nodes/supervisor_node.h"
#include "services/pubsub/in_memory_bus.h"
#include "services/topics/command_source.h"
#include "services/topics/topic_names.h"
#include "node_test_support.h"

namespace ehs::services {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

config::Scenario scenario(double duration_s) {
  return testing_support::stable_condition1(duration_s);
}

// The lockstep loop on one bus with a supervisor that can crash and be
// started again (a fresh SupervisorNode, as a restarted process).
struct Rig {
  explicit Rig(const config::Scenario& s)
      : scenario(s),
        settings(make_loop_settings(s, config::RigConfig())),
        plant(s, settings, bus.publisher<msg::SensorSample>(topics::kSensorSample)),
        filter(s, settings, bus.publisher<msg::FilteredState>(topics::kFilteredState)),
        controller(s, settings, control::LawId::kNarc, bus.publisher<msg::ValveRequest>(topics::kValveRequest)) {
    bus.subscribe<msg::SensorSample>(topics::kSensorSample,
                                     [this](const msg::SensorSample& m, std::int64_t now) {
                                       filter.on_sensor(m, now);
                                       if (sup) sup->on_sensor(m, now);
                                     });
    bus.subscribe<msg::FilteredState>(topics::kFilteredState,
                                      [this](const msg::FilteredState& m, std::int64_t now) {
                                        controller.on_filtered(m, now);
                                      });
    bus.subscribe<msg::ValveRequest>(topics::kValveRequest,
                                     [this](const msg::ValveRequest& m, std::int64_t now) {
                                       if (sup) sup->on_request(m, now);
                                     });
    bus.subscribe<msg::ValveCommand>(topics::kValveCommand,
                                     [this](const msg::ValveCommand& m, std::int64_t now) {
                                       commands.push_back(m);
                                       plant.on_command(m, now);
                                     });
    bus.subscribe<msg::SupervisorStatus>(
        topics::kSupervisorStatus,
        [this](const msg::SupervisorStatus& m, std::int64_t) { status = m; });
    bus.subscribe<msg::ModeAck>(topics::kModeAck,
                                [this](const msg::ModeAck& m, std::int64_t) { acks.push_back(m); });
  }

  void start_supervisor() {
    sup = std::make_unique<SupervisorNode>(
        scenario, settings, bus.publisher<msg::ValveCommand>(topics::kValveCommand),
        bus.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus), SupervisorStart::kAutoRun,
        &bus.publisher<msg::ModeAck>(topics::kModeAck));
  }

  // Delivers, and re-sends the pending sample while the loop waits (lockstep).
  void run_to(std::uint64_t k) {
    while (!plant.finished() && plant.current_sample() < k) {
      if (bus.pump(1) == 0) resend();
    }
  }
  void resend() {
    now_ns += settings.resend_ns;
    bus.set_now(now_ns);
    plant.poll(now_ns);
  }

  msg::ModeAck command(msg::ModeCommandKind kind) {
    msg::ModeCommand c;
    c.request_id(++next_id);
    c.client("test");
    c.command(kind);
    const std::size_t before = acks.size();
    sup->on_command(c, now_ns);
    for (int i = 0; i < 50 && acks.size() == before; ++i) {
      if (bus.pump(1) == 0) resend();
    }
    EXPECT_EQ(acks.size(), before + 1) << "no ack for command " << kind;
    return acks.empty() ? msg::ModeAck() : acks.back();
  }

  config::Scenario scenario;
  InMemoryBus bus;
  LoopSettings settings;
  PlantNode plant;
  FilterNode filter;
  ControllerNode controller;
  std::unique_ptr<SupervisorNode> sup;
  std::vector<msg::ValveCommand> commands;
  std::vector<msg::ModeAck> acks;
  std::optional<msg::SupervisorStatus> status;
  std::int64_t now_ns = 0;
  std::uint64_t next_id = 0;
};

bool from_request(const msg::ValveCommand& c) { return is_request_source(c.source()); }

TEST(RejoinSupervisor, RestartedIntoARunningLockstepLoopWaitsInStandbyUntilArmAndStart) {
  Rig rig(scenario(4.0));
  rig.start_supervisor();
  rig.plant.start(0);
  rig.run_to(1000);
  ASSERT_EQ(rig.sup->mode(), supervisor::Mode::kRunning);  // auto-run from sample 0
  ASSERT_TRUE(from_request(rig.commands.back()));

  // The supervisor crashes: the lockstep plant waits at its pending sample.
  rig.sup.reset();
  rig.bus.pump();
  const std::uint64_t k_crash = rig.plant.current_sample();
  rig.resend();
  rig.bus.pump();
  EXPECT_EQ(rig.plant.current_sample(), k_crash);

  // Its restart sees sample k_crash first: STANDBY, and it says what to do.
  rig.start_supervisor();
  const std::size_t first_new = rig.commands.size();
  rig.resend();
  rig.bus.pump(1);  // the re-sent sample reaches the filter and the supervisor
  EXPECT_EQ(rig.sup->mode(), supervisor::Mode::kStandby);
  char at[32];
  std::snprintf(at, sizeof at, "t=%.3f s", static_cast<double>(k_crash) * 1e-3);
  EXPECT_EQ(rig.sup->mode_reason(),
            "joined a running loop at " + std::string(at) + "; arm and start with ehsctl");

  // The loop moves on with the valve null: no request reaches the plant.
  rig.run_to(k_crash + 500);
  ASSERT_TRUE(rig.status.has_value());  // published on joining
  EXPECT_EQ(rig.status->mode(), msg::MODE_STANDBY);
  EXPECT_EQ(rig.status->mode_reason().to_string(), rig.sup->mode_reason());
  EXPECT_EQ(rig.plant.current_sample(), k_crash + 500);
  ASSERT_GT(rig.commands.size(), first_new + 400);
  for (std::size_t i = first_new; i < rig.commands.size(); ++i) {
    ASSERT_FALSE(from_request(rig.commands[i])) << "command " << i;
    ASSERT_EQ(rig.commands[i].u_ma(), 0.0) << "command " << i;
  }
  EXPECT_EQ(rig.sup->mode(), supervisor::Mode::kStandby);

  // Arm, start: tracking resumes.
  EXPECT_TRUE(rig.command(msg::MODE_CMD_ARM).accepted());
  const msg::ModeAck start = rig.command(msg::MODE_CMD_START);
  EXPECT_TRUE(start.accepted()) << start.reason().to_string();
  EXPECT_EQ(rig.sup->mode(), supervisor::Mode::kRunning);
  const std::size_t after_start = rig.commands.size();
  rig.run_to(k_crash + 1000);
  std::size_t forwarded = 0;
  for (std::size_t i = after_start; i < rig.commands.size(); ++i) {
    forwarded += from_request(rig.commands[i]) ? 1 : 0;
  }
  EXPECT_GT(forwarded, 400u);
}

msg::SensorSample sample_at(std::uint64_t seq, double t) {
  msg::SensorSample m;
  m.stamp().seq(seq);
  m.stamp().sample_time_s(t);
  m.p1(2.42e6);
  m.p2(3.54e6);
  return m;
}

msg::ValveRequest request_for(const msg::SensorSample& m, double u_ma) {
  msg::ValveRequest r;
  r.stamp() = m.stamp();
  r.u_ma(u_ma);
  r.law(msg::LAW_PID);
  return r;
}

// The join window (RigTiming.auto_run_join_window_s) decides, on the first
// sensor sample: within it auto-run as before, past it STANDBY at once.
TEST(RejoinSupervisor, TheJoinWindowDecidesOnTheFirstSensorSample) {
  // 60 s: every first sample below is one of the run's (the sequence guard
  // rejects a seq past the run's last sample and a stamp that is not seq x T).
  const config::Scenario s = scenario(60.0);
  const LoopSettings settings = make_loop_settings(s, config::RigConfig());
  for (const double first_t : {0.0, 0.05, 0.1, 0.101, 0.5, 30.0}) {
    SCOPED_TRACE("first sample at t=" + std::to_string(first_t));
    InMemoryBus bus;
    std::vector<msg::ValveCommand> commands;
    bus.subscribe<msg::ValveCommand>(
        topics::kValveCommand,
        [&](const msg::ValveCommand& c, std::int64_t) { commands.push_back(c); });
    SupervisorNode sup(s, settings, bus.publisher<msg::ValveCommand>(topics::kValveCommand),
                       bus.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus),
                       SupervisorStart::kAutoRun, nullptr, 0.1);
    const auto seq = static_cast<std::uint64_t>(first_t * 1000.0 + 0.5);
    const msg::SensorSample m = sample_at(seq, first_t);
    sup.on_sensor(m, 0);
    const bool late = first_t > 0.1;
    EXPECT_EQ(sup.mode(), late ? supervisor::Mode::kStandby : supervisor::Mode::kInit);
    sup.on_request(request_for(m, 4.0), 0);
    bus.pump();
    ASSERT_EQ(commands.size(), 1u);
    EXPECT_EQ(sup.mode(), late ? supervisor::Mode::kStandby : supervisor::Mode::kRunning);
    EXPECT_EQ(commands[0].u_ma(), late ? 0.0 : 4.0);
    EXPECT_EQ(from_request(commands[0]), !late);
  }
}

// Operated supervisors never auto-run, late or not; their reason stays the
// operated one.
TEST(RejoinSupervisor, AnOperatedSupervisorIsUnchangedByTheWindow) {
  const config::Scenario s = scenario(60.0);  // sample 12345 is one of the run's
  const LoopSettings settings = make_loop_settings(s, config::RigConfig());
  InMemoryBus bus;
  SupervisorNode sup(s, settings, bus.publisher<msg::ValveCommand>(topics::kValveCommand),
                     bus.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus),
                     SupervisorStart::kOperated, nullptr, 0.1);
  const msg::SensorSample m = sample_at(12345, 12.345);
  sup.on_sensor(m, 0);
  sup.on_request(request_for(m, 4.0), 0);
  EXPECT_EQ(sup.mode(), supervisor::Mode::kStandby);
  EXPECT_EQ(sup.mode_reason().find("joined"), std::string::npos) << sup.mode_reason();
}

// --- the cut-off timer ------------------------------------------------------

TEST(CutOffTimer, NeverFiresWhenDisabled) {
  CutOffTimer t(0);
  EXPECT_FALSE(t.update({1}, {}, 0));
  EXPECT_FALSE(t.update({0}, {0}, 1000 * kSecond));
  EXPECT_FALSE(t.fired());
}

TEST(CutOffTimer, FiresOnlyAfterEveryInputWasMatchedOnceAndThenAllWereUnmatchedForTheLimit) {
  CutOffTimer t(5 * kSecond);
  // Input 1 never matched: not armed, whatever the time (the startup timeout's job).
  EXPECT_FALSE(t.update({1, 0}, {0}, 0));
  EXPECT_FALSE(t.update({0, 0}, {0}, 1 * kSecond));
  EXPECT_FALSE(t.update({0, 0}, {0}, 100 * kSecond));
  EXPECT_FALSE(t.armed());
  // Each input matched once, not necessarily together: armed.
  EXPECT_FALSE(t.update({0, 2}, {1}, 101 * kSecond));
  EXPECT_TRUE(t.armed());
  // Everything unmatched from t = 102 s: fires after more than 5 s, not at 5 s.
  EXPECT_FALSE(t.update({0, 0}, {0}, 102 * kSecond));
  EXPECT_EQ(t.unmatched_since_ns(), 102 * kSecond);
  EXPECT_FALSE(t.update({0, 0}, {0}, 107 * kSecond));
  EXPECT_TRUE(t.update({0, 0}, {0}, 107 * kSecond + 1));
  EXPECT_TRUE(t.fired());
  // Fired stays fired: the service is leaving.
  EXPECT_TRUE(t.update({1, 1}, {1}, 108 * kSecond));
}

TEST(CutOffTimer, AnyMatchRestartsTheCount) {
  CutOffTimer t(5 * kSecond);
  EXPECT_FALSE(t.update({1}, {1}, 0));
  EXPECT_FALSE(t.update({0}, {0}, 1 * kSecond));
  EXPECT_FALSE(t.update({1}, {0}, 4 * kSecond));  // a writer came back
  EXPECT_FALSE(t.unmatched_since_ns().has_value());
  EXPECT_FALSE(t.update({0}, {0}, 5 * kSecond));
  EXPECT_FALSE(t.update({0}, {0}, 9 * kSecond));   // 4 s since the restart of the count
  EXPECT_FALSE(t.update({0}, {1}, 9 * kSecond));   // a reader of an output counts too
  EXPECT_FALSE(t.update({0}, {0}, 10 * kSecond));
  EXPECT_FALSE(t.update({0}, {0}, 15 * kSecond));
  EXPECT_TRUE(t.update({0}, {0}, 16 * kSecond));
}

// The plant finished: the service's input is gone, the readers of its output
// are still there. That is not a network cut.
TEST(CutOffTimer, AMatchedOutputIsNotACut) {
  CutOffTimer t(5 * kSecond);
  EXPECT_FALSE(t.update({1}, {1}, 0));
  for (int s = 1; s <= 100; ++s) EXPECT_FALSE(t.update({0}, {1}, s * kSecond));
  EXPECT_FALSE(t.fired());
}

struct FakeReader final : Subscription {
  int n = 0;
  int matched_writers() const override { return n; }
};
// The in-memory twin's writer: its matched readers are its subscribers.
TEST(CutOffWatch, ReadsTheMatchesAndSaysWhyOnce) {
  config::RigTiming timing;
  timing.set_exit_when_cut_off_s(5.0);
  CutOffWatch watch(timing, "ehs-test");
  InMemoryBus bus;
  FakeReader in;
  watch.input(in);
  watch.output(bus.publisher<msg::ValveRequest>(topics::kValveRequest));
  in.n = 1;
  EXPECT_TRUE(watch.ok(0));
  in.n = 0;
  EXPECT_TRUE(watch.ok(1 * kSecond));
  EXPECT_TRUE(watch.ok(6 * kSecond));
  EXPECT_TRUE(watch.what().empty());
  EXPECT_FALSE(watch.ok(6 * kSecond + 1));
  EXPECT_EQ(watch.what(), "every input and output has been unmatched for 5.0 s (network cut?)");
  EXPECT_FALSE(watch.ok(7 * kSecond));
}

TEST(CutOffWatch, AReaderOfTheOutputKeepsTheServiceIn) {
  config::RigTiming timing;
  timing.set_exit_when_cut_off_s(5.0);
  CutOffWatch watch(timing, "ehs-test");
  InMemoryBus bus;
  bus.subscribe<msg::ValveRequest>(topics::kValveRequest,
                                   [](const msg::ValveRequest&, std::int64_t) {});
  FakeReader in;
  watch.input(in);
  watch.output(bus.publisher<msg::ValveRequest>(topics::kValveRequest));
  in.n = 1;
  EXPECT_TRUE(watch.ok(0));
  in.n = 0;
  EXPECT_TRUE(watch.ok(100 * kSecond));
  EXPECT_TRUE(watch.what().empty());
}

TEST(CutOffWatch, TheDefaultNeverExits) {
  CutOffWatch watch(config::RigTiming(), "ehs-test");
  FakeReader in;
  watch.input(in);
  in.n = 1;
  EXPECT_TRUE(watch.ok(0));
  in.n = 0;
  EXPECT_TRUE(watch.ok(1000 * kSecond));
  EXPECT_TRUE(watch.what().empty());
}

}  // namespace
}  // namespace ehs::services
