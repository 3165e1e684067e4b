// RigSupervisor (supervisor/rig_supervisor.h) on scripted arrivals: how the
// rig's supervisor pairs sensor samples with requests, starts, counts misses,
// judges the controller lost and stops, with wall time injected. No DDS.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "supervisor/rig_supervisor.h"
#include "scripted_rig.h"
#include "supervisor_script.h"

namespace ehs::supervisor {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStallNs = 500 * kMs;
constexpr double kJoinWindowS = 0.1;


// Plant sample k at t = k T arrives at wall time k ms (plus any delay given).
class RigScript : public test::ScriptedRig {
 public:
  explicit RigScript(RigStart start = RigStart::kAutoRun, bool lockstep = true,
                     const config::SupervisorConfig& config = config::SupervisorConfig(),
                     std::uint32_t late_answer_periods = 0)
      : ScriptedRig(RigTimingSettings{lockstep, kStallNs, kJoinWindowS, 0, 0, late_answer_periods},
                    start, config) {}
};

TEST(RigPhase, TransitionTable) {
  using P = RigPhase;
  using E = RigEvent;
  EXPECT_EQ(next_phase(P::kAwaitingFirstSample, E::kFirstSampleFromStart), P::kAwaitingFirstRequest);
  EXPECT_EQ(next_phase(P::kAwaitingFirstSample, E::kFirstSampleLate), P::kOperated);
  EXPECT_EQ(next_phase(P::kAwaitingFirstSample, E::kFirstRequest), P::kAwaitingFirstSample);
  EXPECT_EQ(next_phase(P::kAwaitingFirstRequest, E::kFirstRequest), P::kStarted);
  EXPECT_EQ(next_phase(P::kOperated, E::kFirstRequest), P::kStarted);
  EXPECT_EQ(next_phase(P::kOperated, E::kFirstSampleLate), P::kOperated);
  EXPECT_EQ(next_phase(P::kStarted, E::kFirstSampleFromStart), P::kStarted);
  for (P p : {P::kAwaitingFirstSample, P::kAwaitingFirstRequest, P::kOperated, P::kStarted}) {
    EXPECT_EQ(next_phase(p, E::kStop), P::kStopped);
  }
  for (E e : {E::kFirstSampleFromStart, E::kFirstSampleLate, E::kFirstRequest, E::kStop}) {
    EXPECT_EQ(next_phase(P::kStopped, e), P::kStopped);  // absorbing
  }
  EXPECT_FALSE(steps_samples(P::kAwaitingFirstSample));
  EXPECT_FALSE(steps_samples(P::kAwaitingFirstRequest));
  EXPECT_TRUE(steps_samples(P::kOperated));
  EXPECT_TRUE(steps_samples(P::kStarted));
  EXPECT_FALSE(steps_samples(P::kStopped));
}

TEST(RigSupervisor, AutoRunFromTheStartWaitsForTheFirstRequestThenRunsItsLaw) {
  RigScript s;
  s.sensor(0);
  EXPECT_EQ(s.rig.phase(), RigPhase::kAwaitingFirstRequest);
  EXPECT_TRUE(s.out.commands.empty());  // nothing steps before the first request
  EXPECT_EQ(s.rig.mode(), Mode::kInit);
  s.request(0, 1.5, false, "pid");
  EXPECT_EQ(s.rig.phase(), RigPhase::kStarted);
  EXPECT_EQ(s.rig.mode(), Mode::kRunning);
  EXPECT_EQ(s.rig.status().active_law, "pid");
  ASSERT_EQ(s.out.commands.size(), 1u);
  EXPECT_EQ(s.last().stamp.seq, 0u);
  EXPECT_EQ(s.last().source, CommandSource::kRequest);
  EXPECT_DOUBLE_EQ(s.last().u_ma, 1.5);
  EXPECT_EQ(s.rig.status().commands_forwarded, 1u);
}

TEST(RigSupervisor, LockstepRequestAheadOfItsSampleWaitsAndEachSampleStepsOnce) {
  RigScript s;
  s.answered(0, 1.0);
  s.request(1, 2.0);  // overtook sensor sample 1
  EXPECT_EQ(s.out.commands.size(), 1u);
  s.sensor(1);
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().stamp.seq, 1u);
  EXPECT_DOUBLE_EQ(s.last().u_ma, 2.0);
  // A re-sent request and a re-sent sample: no second step, the same answer.
  const SupervisorCounters before = s.rig.status().counters;
  s.request(1, 2.0, /*repeat=*/true);
  ASSERT_EQ(s.out.commands.size(), 3u);
  EXPECT_EQ(s.last().stamp.seq, 1u);
  EXPECT_DOUBLE_EQ(s.last().u_ma, 2.0);
  s.sensor(1, /*repeat=*/true);  // the controller answers it: not this class's to repeat
  EXPECT_EQ(s.out.commands.size(), 3u);
  EXPECT_EQ(s.rig.status().counters.missed_requests, before.missed_requests);
  EXPECT_EQ(s.rig.status().commands_forwarded, 2u);
  // A request for a sample already overtaken counts nothing and answers nothing.
  s.answered(2, 3.0);
  s.request(1, 9.0);
  EXPECT_EQ(s.out.commands.size(), 4u);
  EXPECT_DOUBLE_EQ(s.last().u_ma, 3.0);
}

TEST(RigSupervisor, RealTimeMissIsSteppedWhenTheNextSampleArrives) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false);
  s.answered(0, 1.0);
  // Samples 1..3 get no request: misses 1..3 hold the last request (no message:
  // the plant holds). The fourth miss is past the tolerated 3: a safe answer.
  for (std::uint64_t k = 1; k <= 4; ++k) s.sensor(k);
  EXPECT_EQ(s.out.commands.size(), 1u);
  EXPECT_EQ(s.rig.status().consecutive_misses, 3u);
  s.sensor(5);
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().stamp.seq, 5u);  // answered on the sample that revealed the miss
  EXPECT_EQ(s.last().source, CommandSource::kSafeNull);
  EXPECT_TRUE(s.rig.safe_state());
  EXPECT_NE(s.rig.fault_reason().find("4 consecutive valve requests missing"), std::string::npos)
      << s.rig.fault_reason();
  // A fresh request for the newest sample: forwarded again.
  s.request(5, 1.0);
  EXPECT_EQ(s.last().source, CommandSource::kRequest);
  EXPECT_FALSE(s.rig.safe_state());
}

// late_answer_periods = 2: a loop slower than T (every request comes after
// its sample's successor) still steps each sample with its own request.
TEST(RigSupervisor, RealTimeLateRequestsWithinTheLatePeriodsStepTheirOwnSamples) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false, config::SupervisorConfig(), 2);
  s.answered(0, 1.0);
  s.sensor(1);
  for (std::uint64_t k = 1; k <= 50; ++k) {
    s.sensor(k + 1);  // the successor comes first
    s.request(k, 1.0 + 0.01 * static_cast<double>(k));
    ASSERT_EQ(s.last().stamp.seq, k);  // answered with its own sample's stamp
    EXPECT_EQ(s.last().source, CommandSource::kRequest);
    EXPECT_DOUBLE_EQ(s.last().u_ma, 1.0 + 0.01 * static_cast<double>(k));
  }
  EXPECT_EQ(s.rig.status().counters.missed_requests, 0u);
  EXPECT_EQ(s.rig.status().commands_forwarded, 51u);
  EXPECT_FALSE(s.rig.safe_state());
}

// The same loop with the default 0: each request is overtaken and the rig
// goes to its safe state (what the secure container rig did on a slow host).
TEST(RigSupervisor, RealTimeLateRequestsWithoutLatePeriodsAreMisses) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false);
  s.answered(0, 1.0);
  s.sensor(1);
  for (std::uint64_t k = 1; k <= 50; ++k) {
    s.sensor(k + 1);
    s.request(k, 1.0);
  }
  EXPECT_EQ(s.rig.status().commands_forwarded, 1u);  // sample 0's alone
  EXPECT_GE(s.rig.status().counters.missed_requests, 4u);
  EXPECT_TRUE(s.rig.safe_state());
}

TEST(RigSupervisor, RealTimeMissWithLatePeriodsIsSteppedOnlyWhenThatManyMoreSamplesArrived) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false, config::SupervisorConfig(), 2);
  s.answered(0, 1.0);
  s.sensor(1);
  s.sensor(2);
  s.sensor(3);  // sample 1 may still wait for samples 2 and 3
  EXPECT_EQ(s.rig.status().counters.missed_requests, 0u);
  s.sensor(4);  // now sample 1 is a miss (held: no message)
  EXPECT_EQ(s.rig.status().counters.missed_requests, 1u);
  EXPECT_EQ(s.out.commands.size(), 1u);
  // Sample 3's request: sample 2, still waiting, is a miss; 3 steps with it.
  s.request(3, 2.0);
  EXPECT_EQ(s.rig.status().counters.missed_requests, 2u);
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().stamp.seq, 3u);
  EXPECT_EQ(s.last().source, CommandSource::kRequest);
  // A request for a sample already stepped as a miss answers nothing.
  s.request(1, 9.0);
  s.request(2, 9.0);
  EXPECT_EQ(s.out.commands.size(), 2u);
  // The newest one's request: nothing older is waiting any more.
  s.request(4, 3.0);
  ASSERT_EQ(s.out.commands.size(), 3u);
  EXPECT_EQ(s.last().stamp.seq, 4u);
  EXPECT_EQ(s.rig.status().counters.missed_requests, 2u);
}

TEST(RigSupervisor, RealTimeSafeAnswerWithLatePeriodsGoesToTheNewestSample) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false, config::SupervisorConfig(), 1);
  s.answered(0, 1.0);
  // No request at all: misses 1..3 hold, the fourth is past the tolerated 3.
  for (std::uint64_t k = 1; k <= 5; ++k) s.sensor(k);
  EXPECT_EQ(s.rig.status().consecutive_misses, 3u);
  EXPECT_EQ(s.out.commands.size(), 1u);
  s.sensor(6);  // sample 4 is the fourth miss: a safe answer, for sample 6
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().stamp.seq, 6u);
  EXPECT_EQ(s.last().source, CommandSource::kSafeNull);
  EXPECT_TRUE(s.rig.safe_state());
  s.request(5, 1.0);  // late, but its sample still waits: fresh again
  EXPECT_EQ(s.last().stamp.seq, 5u);
  EXPECT_EQ(s.last().source, CommandSource::kRequest);
  EXPECT_FALSE(s.rig.safe_state());
}

TEST(RigSupervisor, TooLateRequestIsDroppedNonFiniteOneIsPairedAndRejected) {
  RigScript s;
  s.answered(0, 1.0);
  s.sensor(1);
  RequestArrival late;
  late.stamp = s.stamp(1);
  late.u_ma = 2.0;
  late.too_late = true;
  s.rig.on_request(late, s.now);
  EXPECT_EQ(s.out.commands.size(), 1u);
  s.request(1, std::numeric_limits<double>::quiet_NaN());
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().source, CommandSource::kHeldRequest);  // a miss: the last request held
  EXPECT_EQ(s.rig.status().counters.rejected(RequestRejection::kNonFinite), 1u);
}

TEST(RigSupervisor, LockstepStallJudgesTheControllerLostAndKeepsTheRigMoving) {
  RigScript s;
  s.answered(0, 1.0);
  s.sensor(1);
  s.now += kStallNs;  // exactly the timeout: not yet
  s.rig.poll(s.now);
  EXPECT_TRUE(s.rig.controller_alive());
  s.now += 1;
  s.rig.poll(s.now);
  EXPECT_FALSE(s.rig.controller_alive());
  EXPECT_EQ(s.rig.mode(), Mode::kFault);
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().stamp.seq, 1u);  // the pending sample answered at once
  EXPECT_EQ(s.last().source, CommandSource::kSafeNull);
  EXPECT_NE(s.rig.fault_reason().find("controller stalled: no valve request for the pending "
                                      "sample at t=0.001 s"),
            std::string::npos)
      << s.rig.fault_reason();
  EXPECT_NE(s.rig.status().fault_history.find("controller stalled"), std::string::npos);
  // The plant re-sends sample 1: the same answer. Sample 2 is stepped on arrival.
  s.sensor(1, /*repeat=*/true);
  EXPECT_EQ(s.out.commands.size(), 3u);
  s.sensor(2);
  ASSERT_EQ(s.out.commands.size(), 4u);
  EXPECT_EQ(s.last().stamp.seq, 2u);
  // The controller answers again: alive (the fault stays latched until reset).
  s.sensor(3);
  s.request(3, 1.0);
  EXPECT_TRUE(s.rig.controller_alive());
  EXPECT_EQ(s.rig.mode(), Mode::kFault);
}

TEST(RigSupervisor, NoStallBeforeTheRunStarts) {
  RigScript s;
  s.sensor(0);
  s.now += 10 * kStallNs;
  s.rig.poll(s.now);
  EXPECT_TRUE(s.rig.controller_alive());
  EXPECT_TRUE(s.out.commands.empty());
}

TEST(RigSupervisor, LivelinessLostAnswersThePendingSample) {
  RigScript s;
  s.answered(0, 1.0);
  s.sensor(1);
  s.rig.on_liveliness(false, s.now);
  EXPECT_FALSE(s.rig.controller_alive());
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().stamp.seq, 1u);
  EXPECT_NE(s.rig.fault_reason().find("liveliness of ehs/valve_request expired at t=0.001 s"),
            std::string::npos)
      << s.rig.fault_reason();
  s.rig.on_liveliness(true, s.now);
  EXPECT_TRUE(s.rig.controller_alive());
}

TEST(RigSupervisor, JoiningARunningLoopGoesToStandbyAndIsOperated) {
  RigScript s;
  s.sensor(5000);  // t = 5 s, past the join window
  EXPECT_EQ(s.rig.phase(), RigPhase::kOperated);
  EXPECT_EQ(s.rig.mode(), Mode::kStandby);
  EXPECT_EQ(s.out.statuses, 1);
  EXPECT_NE(s.rig.mode_reason().find("joined a running loop"), std::string::npos)
      << s.rig.mode_reason();
  s.request(5000, 1.0);
  EXPECT_EQ(s.rig.mode(), Mode::kStandby);  // never auto-run
  EXPECT_EQ(s.last().source, CommandSource::kIdle);
  s.command(CommandKind::kArm);
  s.answered(5001, 1.0);
  s.command(CommandKind::kStart);
  s.answered(5002, 1.0);
  EXPECT_EQ(s.rig.mode(), Mode::kRunning);
  ASSERT_EQ(s.out.acks.size(), 2u);
  EXPECT_TRUE(s.out.acks[1].accepted);
  EXPECT_EQ(s.out.acks[1].client, "test");
  EXPECT_EQ(s.last().source, CommandSource::kRequest);
}

// Real time, the loop lagging: a start that arrives while samples are being
// stepped as misses waits for the next step with a request instead of being
// refused "no valid valve request" on a miss step (container.restart on a
// slow host: three starts refused in a row).
// Real time, joined a running loop at sample 5000 and armed on 5001.
void join_and_arm(RigScript& s) {
  s.sensor(5000);  // joined a running loop: STANDBY
  s.command(CommandKind::kArm);
  s.answered(5001, 1.0);
  ASSERT_EQ(s.rig.mode(), Mode::kArmed);
}

TEST(RigSupervisor, RealTimeStartWaitsForAStepWithARequest) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false);
  join_and_arm(s);
  for (std::uint64_t k = 5002; k <= 5005; ++k) s.sensor(k);  // 5002..5004 missed
  s.command(CommandKind::kStart);
  s.sensor(5006);  // 5005 is a miss step, its last valid request 4 ms old
  EXPECT_EQ(s.rig.mode(), Mode::kArmed);
  EXPECT_EQ(s.out.acks.size(), 1u);  // the start not judged yet
  s.request(5006, 1.0);
  EXPECT_EQ(s.rig.mode(), Mode::kRunning);
  ASSERT_EQ(s.out.acks.size(), 2u);
  EXPECT_TRUE(s.out.acks[1].accepted) << s.out.acks[1].reason;
}

TEST(RigSupervisor, RealTimeStartWithoutAnyRequestIsRefusedAfterTheIdleWait) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false);
  join_and_arm(s);
  s.command(CommandKind::kStart);
  std::uint64_t k = 5002;
  for (; s.out.acks.size() < 2 && k < 5100; ++k) s.sensor(k);
  ASSERT_EQ(s.out.acks.size(), 2u);
  EXPECT_FALSE(s.out.acks[1].accepted);
  EXPECT_NE(s.out.acks[1].reason.find("no valid valve request"), std::string::npos)
      << s.out.acks[1].reason;
  // Judged once it had waited the idle bound (one sample per ms), not later.
  const auto waited_ms = static_cast<std::int64_t>(k - 5002);
  EXPECT_GE(waited_ms * 1'000'000, RigSupervisor::kIdleCommandWaitNs);
  EXPECT_LE(waited_ms * 1'000'000, RigSupervisor::kIdleCommandWaitNs + 3'000'000);
  EXPECT_EQ(s.rig.mode(), Mode::kArmed);
}

TEST(RigSupervisor, RealTimeEstopBehindAWaitingStartIsNotDelayed) {
  RigScript s(RigStart::kAutoRun, /*lockstep=*/false);
  join_and_arm(s);
  s.sensor(5002);
  s.command(CommandKind::kStart);
  s.command(CommandKind::kEstop);
  s.sensor(5003);  // a miss step: the start is judged (refused), the estop next
  s.sensor(5004);
  EXPECT_EQ(s.rig.mode(), Mode::kEstop);
  EXPECT_EQ(s.out.acks.size(), 3u);
}

// A scenario's law_switch list goes through the supervisor as an operator's
// switch would: handled in the step of its sample (waiting for that sample's
// request in lockstep), acknowledged to "scenario", counted, the active law
// updated; as ehs-sim's supervisor does (sim/closed_loop.cpp).
TEST(RigSupervisor, ScheduledSwitchesAreHandledInTheStepOfTheirSample) {
  RigScript s;
  s.rig.schedule_switches({{3, "pid", true}, {5, "drc", false}});
  for (std::uint64_t k = 0; k < 3; ++k) s.answered(k, 1.0);
  EXPECT_EQ(s.rig.status().active_law, "narc");
  s.sensor(3);
  EXPECT_EQ(s.rig.status().active_law, "narc");  // not before sample 3 is stepped
  EXPECT_TRUE(s.out.acks.empty());
  s.request(3, 1.0, false, "pid");
  EXPECT_EQ(s.rig.status().active_law, "pid");
  EXPECT_EQ(s.rig.status().law_switches, 1u);
  EXPECT_FALSE(s.rig.status().reset_estimates);
  ASSERT_EQ(s.out.acks.size(), 1u);
  EXPECT_TRUE(s.out.acks[0].accepted) << s.out.acks[0].reason;
  EXPECT_EQ(s.out.acks[0].client, "scenario");
  s.answered(4, 1.0);
  EXPECT_EQ(s.rig.status().law_switches, 1u);
  s.answered(5, 1.0);
  EXPECT_EQ(s.rig.status().active_law, "drc");
  EXPECT_EQ(s.rig.status().law_switches, 2u);
  EXPECT_TRUE(s.rig.status().reset_estimates);  // keep_estimates: false
  EXPECT_EQ(s.last().source, CommandSource::kRequest);  // the valve is untouched by a switch
  EXPECT_EQ(s.last().u_ma, 1.0);
}

// ESTOP refuses an operator's switch, but not the scenario's: the controller
// makes a scheduled switch at its sample whatever the mode, so the supervisor
// must record it too, or after reset it would name a law the controller no
// longer runs. Without Guard::kScheduledSwitch the ack was a rejection and
// the active law stayed narc.
TEST(RigSupervisor, AScheduledSwitchIsRecordedEvenInEstop) {
  RigScript s;
  s.rig.schedule_switches({{4, "drc", true}});
  for (std::uint64_t k = 0; k < 2; ++k) s.answered(k, 1.0);
  s.command(CommandKind::kEstop);
  s.answered(2, 1.0);
  ASSERT_EQ(s.rig.mode(), Mode::kEstop);
  s.command(CommandKind::kSwitchLaw, "pid");  // an operator's: refused
  s.answered(3, 1.0);
  s.answered(4, 1.0);
  EXPECT_EQ(s.rig.mode(), Mode::kEstop);
  ASSERT_EQ(s.out.acks.size(), 3u);
  EXPECT_FALSE(s.out.acks[1].accepted) << s.out.acks[1].reason;
  EXPECT_TRUE(s.out.acks[2].accepted) << s.out.acks[2].reason;
  EXPECT_EQ(s.out.acks[2].client, "scenario");
  EXPECT_EQ(s.rig.status().active_law, "drc");
}

TEST(RigSupervisor, OperatedTakesTheControllersLawWithoutAnAck) {
  RigScript s(RigStart::kOperated);
  EXPECT_EQ(s.rig.phase(), RigPhase::kOperated);
  s.sensor(0);
  s.request(0, 0.0, false, "pid");
  EXPECT_EQ(s.rig.phase(), RigPhase::kStarted);
  EXPECT_EQ(s.rig.status().active_law, "pid");
  EXPECT_TRUE(s.out.acks.empty());
  EXPECT_EQ(s.rig.status().law_switches, 0u);
}

TEST(RigSupervisor, QueuedCommandIsHandledByAnIdleStepWhenNoSampleComes) {
  RigScript s(RigStart::kOperated);
  s.answered(0, 0.0);
  s.command(CommandKind::kArm);
  s.now += RigSupervisor::kIdleCommandWaitNs;
  s.rig.poll(s.now);
  EXPECT_TRUE(s.out.acks.empty());  // not waited long enough
  s.now += 1;
  s.rig.poll(s.now);
  ASSERT_EQ(s.out.acks.size(), 1u);
  EXPECT_TRUE(s.out.acks[0].accepted);
  EXPECT_EQ(s.rig.mode(), Mode::kArmed);
  EXPECT_EQ(s.out.commands.size(), 1u);  // the same sample again: no new answer
}

// Issue 11: the fault history of an estop names its sender, the client it
// claims to be and the participant it came from (the node's text from
// SampleInfo and discovery), so a foreign estop is traceable.
TEST(RigSupervisor, EstopInTheFaultHistoryNamesItsClientAndParticipant) {
  RigScript s;
  s.answered(0, 1.0);
  s.rig.on_command(RigCommand{9, static_cast<std::uint32_t>(CommandKind::kEstop), "",
                              "ehsctl@4242", false,
                              "01.0f.a3.5e.c2.11.00.00.01.00.00.00 (ehsctl)"},
                   s.now);
  s.answered(1, 1.0);
  EXPECT_EQ(s.rig.mode(), Mode::kEstop);
  EXPECT_NE(s.rig.status().fault_history.find(
                "(command from ehsctl@4242, participant 01.0f.a3.5e.c2.11.00.00.01.00.00.00 "
                "(ehsctl))"),
            std::string::npos)
      << s.rig.status().fault_history;
}

// A command with no client name from an unknown participant still says so.
TEST(RigSupervisor, EstopFromAnUnnamedSenderSaysWhatIsUnknown) {
  RigScript s;
  s.answered(0, 1.0);
  s.rig.on_command(RigCommand{9, static_cast<std::uint32_t>(CommandKind::kEstop), "", "", false,
                              "01.0f.00.00.00.00.00.00.00.00.00.07 (intruder)"},
                   s.now);
  s.answered(1, 1.0);
  EXPECT_NE(s.rig.status().fault_history.find(
                "(command from unnamed client, participant 01.0f.00.00.00.00.00.00.00.00.00.07 "
                "(intruder))"),
            std::string::npos)
      << s.rig.status().fault_history;
}

// Issue 11, point 5: ehsctl re-sends a command whose ack did not come, with
// the same request id. The supervisor executes it once: a repeat while it is
// queued is dropped, a repeat after it was answered gets the same ack again
// (the first ack was lost), and the switch is counted once.
TEST(RigSupervisor, ARepeatedCommandRunsOnceAndARepeatAfterItsAckGetsTheSameAck) {
  RigScript s(RigStart::kOperated);
  s.answered(0, 0.0);
  const RigCommand sw{77, static_cast<std::uint32_t>(CommandKind::kSwitchLaw), "pid", "ehsctl@9",
                      false, ""};
  s.rig.on_command(sw, s.now);
  s.rig.on_command(sw, s.now);  // re-sent before the step: dropped
  s.answered(1, 0.0);
  s.answered(2, 0.0);
  ASSERT_EQ(s.out.acks.size(), 1u);
  EXPECT_TRUE(s.out.acks[0].accepted);
  EXPECT_EQ(s.rig.status().law_switches, 1u);
  s.rig.on_command(sw, s.now);  // re-sent after the ack: the same ack, nothing executed
  ASSERT_EQ(s.out.acks.size(), 2u);
  EXPECT_EQ(s.out.acks[1].request_id, 77u);
  EXPECT_EQ(s.out.acks[1].client, "ehsctl@9");
  EXPECT_EQ(s.out.acks[1].reason, s.out.acks[0].reason);
  EXPECT_EQ(s.out.acks[1].mode_after, s.out.acks[0].mode_after);
  s.answered(3, 0.0);
  EXPECT_EQ(s.out.acks.size(), 2u);
  EXPECT_EQ(s.rig.status().law_switches, 1u);
  // The same request id from another client is another command.
  s.rig.on_command(RigCommand{77, static_cast<std::uint32_t>(CommandKind::kSwitchLaw), "drc",
                              "ehsctl@10", false, ""},
                   s.now);
  s.answered(4, 0.0);
  ASSERT_EQ(s.out.acks.size(), 3u);
  EXPECT_EQ(s.rig.status().law_switches, 2u);
}

TEST(CommandLog, ForgetsTheOldestBeyondItsCapacity) {
  CommandLog log(2);
  EXPECT_EQ(log.arrived("a", 1), CommandLog::Seen::kNew);
  EXPECT_EQ(log.arrived("a", 1), CommandLog::Seen::kQueued);
  log.answered("a", 1, LoggedAck{true, "ok", Mode::kArmed});
  EXPECT_EQ(log.arrived("a", 1), CommandLog::Seen::kAnswered);
  EXPECT_EQ(log.answer("a", 1)->reason, "ok");
  EXPECT_EQ(log.arrived("b", 1), CommandLog::Seen::kNew);
  EXPECT_EQ(log.arrived("c", 1), CommandLog::Seen::kNew);
  EXPECT_EQ(log.arrived("a", 1), CommandLog::Seen::kNew);  // forgotten
  EXPECT_EQ(log.arrived("x", 0), CommandLog::Seen::kNew);
  EXPECT_EQ(log.arrived("x", 0), CommandLog::Seen::kNew);  // id 0: never remembered
}

TEST(RigSupervisor, UnknownCommandKindIsRejectedByName) {
  RigScript s(RigStart::kOperated);
  s.rig.on_command(RigCommand{7, 42, "", "ehsctl", false, ""}, s.now);
  ASSERT_EQ(s.out.acks.size(), 1u);
  EXPECT_FALSE(s.out.acks[0].accepted);
  EXPECT_EQ(s.out.acks[0].request_id, 7u);
  EXPECT_EQ(s.out.acks[0].reason,
            "unknown command kind 42 (expected arm, start, hold, stop, estop, reset or switch)");
}

TEST(RigSupervisor, StopAnswersEverySampleWithNullAndIgnoresRequests) {
  RigScript s;
  s.answered(0, 1.0);
  s.sensor(1);
  s.rig.stop("supervisor stopped", s.now);
  EXPECT_EQ(s.rig.phase(), RigPhase::kStopped);
  ASSERT_EQ(s.out.commands.size(), 2u);
  EXPECT_EQ(s.last().stamp.seq, 1u);
  EXPECT_DOUBLE_EQ(s.last().u_ma, 0.0);
  EXPECT_TRUE(s.rig.safe_state());
  EXPECT_EQ(s.rig.fault_reason(), "supervisor stopped");
  EXPECT_EQ(s.rig.mode_reason(), "supervisor stopped");
  s.request(1, 5.0);
  EXPECT_EQ(s.out.commands.size(), 2u);
  s.sensor(1, /*repeat=*/true);  // its own answer, again
  ASSERT_EQ(s.out.commands.size(), 3u);
  EXPECT_DOUBLE_EQ(s.last().u_ma, 0.0);
  s.sensor(2);
  ASSERT_EQ(s.out.commands.size(), 4u);
  EXPECT_EQ(s.last().stamp.seq, 2u);
  EXPECT_DOUBLE_EQ(s.last().u_ma, 0.0);
  const int statuses = s.out.statuses;
  s.rig.stop("again", s.now);  // once only
  EXPECT_EQ(s.out.statuses, statuses);
  EXPECT_EQ(s.rig.fault_reason(), "supervisor stopped");
}

}  // namespace
}  // namespace ehs::supervisor
