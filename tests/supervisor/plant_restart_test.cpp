// A restarted plant rejoins without restarting the rig (issue 11, finding 3):
// RigSupervisor::restart_plant and Supervisor::restart_plant forget the old
// plant run (its newest sample and seq, its time, the watchdog's progress),
// so the new run's samples from seq 0 are stepped again; FAULT ("plant
// lost") stays latched and the valve safe until reset, arm and start, then
// the requests reach the new plant. Wall time is injected; no DDS.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "supervisor/rig_supervisor.h"
#include "supervisor/supervisor.h"
#include "scripted_rig.h"
#include "supervisor_script.h"

namespace ehs::supervisor {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT = kMs;  // the sample period
constexpr double kU = 1.0;        // every request's current, mA


// The rig supervisor with its watchdog on (T = 1 ms, the default periods).
struct Rig : test::ScriptedRig {
  explicit Rig(bool lockstep)
      : ScriptedRig(RigTimingSettings{lockstep, 500 * kMs, 0.1, kT, 100000}) {
    run_id = 1;
  }
  void run(std::uint64_t from, std::uint64_t n) { ScriptedRig::run(from, n, kU); }
};

TEST(RigSupervisorPlantRestart, NewRunIsSteppedSafeUntilResetArmStartThenTheRequestsReachIt) {
  for (bool lockstep : {true, false}) {
    SCOPED_TRACE(lockstep ? "lockstep" : "real time");
    Rig r(lockstep);
    r.run(0, 200);
    ASSERT_EQ(r.rig.mode(), Mode::kRunning);
    // The plant dies: FAULT "plant lost" on the wall clock.
    for (std::int64_t waited = 0; r.rig.mode() != Mode::kFault && waited < 1000 * kMs;
         waited += kT) {
      r.now += kT;
      r.rig.poll(r.now);
    }
    ASSERT_EQ(r.rig.mode(), Mode::kFault);
    EXPECT_EQ(r.rig.fault_reason().rfind("plant lost", 0), 0u) << r.rig.fault_reason();

    // A new ehs-plant: a new run, seq 0 again.
    r.rig.restart_plant();
    r.run_id = 2;
    const std::size_t sent = r.out.commands.size();
    r.run(0, 50);
    // Every sample of the new run is answered, safe: nothing commands it yet.
    ASSERT_GE(r.out.commands.size(), sent + 49);
    for (std::size_t i = sent; i < r.out.commands.size(); ++i) {
      const RigValveCommand& c = r.out.commands[i];
      EXPECT_TRUE(is_safe(c.source)) << i;
      EXPECT_EQ(c.u_ma, 0.0) << i;  // no hold position of the old run: null
      EXPECT_EQ(c.stamp.run_id, 2u) << i;
    }
    EXPECT_EQ(r.out.commands.back().stamp.seq, 49u);
    EXPECT_EQ(r.rig.mode(), Mode::kFault);  // latched until the operator resets
    EXPECT_TRUE(r.rig.safe_state());

    // reset, arm, start: each accepted, then the requests reach the new plant.
    const std::size_t acks = r.out.acks.size();
    std::uint64_t k = 50;
    for (CommandKind kind : {CommandKind::kReset, CommandKind::kArm, CommandKind::kStart}) {
      r.command(kind);
      r.run(k, 5);
      k += 5;
    }
    ASSERT_EQ(r.out.acks.size(), acks + 3);
    for (std::size_t i = acks; i < acks + 3; ++i) {
      EXPECT_TRUE(r.out.acks[i].accepted) << r.out.acks[i].reason;
    }
    EXPECT_EQ(r.out.acks[acks].mode_after, Mode::kStandby);
    EXPECT_EQ(r.rig.mode(), Mode::kRunning);
    EXPECT_EQ(r.out.commands.back().stamp.seq, k - 1);
    EXPECT_EQ(r.out.commands.back().source, CommandSource::kRequest);
    EXPECT_DOUBLE_EQ(r.out.commands.back().u_ma, kU);
    EXPECT_TRUE(r.rig.fault_reason().empty()) << r.rig.fault_reason();
    EXPECT_NE(r.rig.status().fault_history.find("plant lost"), std::string::npos);
  }
}

// The scenario's scheduled switches start over with a new run, at the new
// run's samples and whatever the mode (FAULT records a switch), so the
// supervisor names the law the controller runs (the controller makes them
// again too: PlantRestartRelays.ANewRunMakesTheScheduledSwitchesAgain).
TEST(RigSupervisorPlantRestart, TheScheduleStartsOverInANewRun) {
  Rig r(true);
  r.rig.schedule_switches({{100, "drc", true}, {200, "pid", true}});
  r.run(0, 300);
  ASSERT_EQ(r.rig.status().active_law, "pid");
  ASSERT_EQ(r.rig.status().law_switches, 2u);
  r.rig.restart_plant();
  r.run_id = 2;
  r.run(0, 150);
  EXPECT_EQ(r.rig.mode(), Mode::kFault);  // a new run while RUNNING: plant lost
  EXPECT_EQ(r.rig.status().active_law, "drc") << "the switch at sample 100, made again";
  EXPECT_EQ(r.rig.status().law_switches, 3u);
  r.run(150, 100);
  EXPECT_EQ(r.rig.status().active_law, "pid");
  EXPECT_EQ(r.rig.status().law_switches, 4u);
}

// A new run before the watchdog judged the old plant lost (a plant restarted
// faster than the bound, or a second plant of the same name taking over):
// the loop was RUNNING, nothing latched. The new run's first step latches
// FAULT as a lost plant, and every sample of it is answered safe.
TEST(RigSupervisorPlantRestart, ANewRunWhileRunningLatchesPlantLost) {
  for (bool lockstep : {true, false}) {
    SCOPED_TRACE(lockstep ? "lockstep" : "real time");
    Rig r(lockstep);
    r.run(0, 200);
    ASSERT_EQ(r.rig.mode(), Mode::kRunning);
    r.rig.restart_plant();
    r.run_id = 2;
    const std::size_t sent = r.out.commands.size();
    r.run(0, 20);
    EXPECT_EQ(r.rig.mode(), Mode::kFault);
    EXPECT_EQ(r.rig.fault_reason().rfind("plant lost: a new plant run began while RUNNING", 0), 0u)
        << r.rig.fault_reason();
    ASSERT_GT(r.out.commands.size(), sent);
    for (std::size_t i = sent; i < r.out.commands.size(); ++i) {
      EXPECT_TRUE(is_safe(r.out.commands[i].source)) << i;
      EXPECT_EQ(r.out.commands[i].u_ma, 0.0) << i;
    }
  }
}

TEST(RigSupervisorPlantRestart, ControlWithoutRestartTheNewRunIsNeverAnswered) {
  Rig r(/*lockstep=*/true);
  r.run(0, 200);
  for (int i = 0; i < 1000 && r.rig.mode() != Mode::kFault; ++i) r.rig.poll(r.now += kT);
  ASSERT_EQ(r.rig.mode(), Mode::kFault);
  const std::size_t sent = r.out.commands.size();
  r.run_id = 2;
  r.run(0, 50);  // seq 0.. below the stepped 199: never stepped, never answered
  EXPECT_EQ(r.out.commands.size(), sent);
}

// The facade: time, request seq and measurement begin again.
TEST(SupervisorPlantRestart, TimeRequestSeqAndMeasurementBeginAgain) {
  Supervisor sup(config::SupervisorConfig(), 10.0);
  sup.force_running("narc");
  SupervisorInput in;
  for (std::uint64_t k = 0; k < 300; ++k) {
    in.t = static_cast<double>(k) * test::kSampleTime;
    plant::SensorSample m;
    m.seq = k;
    m.t = in.t;
    m.p1 = test::kNominalP1;
    m.p2 = test::kNominalP2;
    in.measurement = m;
    in.request = ValveRequest{kU, k, in.t};
    sup.step(in);
  }
  const std::uint64_t accepted = sup.counters().requests_accepted;
  in.t = 0.0;
  in.measurement->seq = 0;
  in.measurement->t = 0.0;
  in.request = ValveRequest{kU, 0, 0.0};
  EXPECT_THROW(sup.step(in), std::invalid_argument);  // without: t went back
  sup.restart_plant();
  const SupervisorOutput& out = sup.step(in);
  EXPECT_EQ(sup.counters().requests_accepted, accepted + 1);  // seq 0 is not out of order
  EXPECT_EQ(sup.counters().measurements_out_of_order, 0u);
  EXPECT_EQ(out.source, CommandSource::kRequest);
  EXPECT_EQ(out.mode, Mode::kRunning);
}

}  // namespace
}  // namespace ehs::supervisor
