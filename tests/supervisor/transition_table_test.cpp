// Every row of the declared transition table fires as declared, every command
// without a row is rejected with its reason, and docs/supervisor.md quotes the
// table as it is in the code.

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "supervisor/mode_machine.h"
#include "supervisor/transition_table.h"

namespace ehs::supervisor {
namespace {

constexpr double kT = 12.345;

MachineState state_in(Mode mode) {
  MachineState s;
  s.mode = mode;
  s.active_law = "narc";
  if (mode == Mode::kFault) s.latched = FaultRecord{FaultCause::kControllerLost, 3.0, "controller lost at t=3.000 s", {}};
  if (mode == Mode::kEstop) s.latched = FaultRecord{FaultCause::kEmergencyStop, 3.0, "emergency stop (request 1) at t=3.000 s", {}};
  return s;
}

// Inputs under which no condition has a row in `mode`.
MachineInputs quiet(Mode mode) {
  MachineInputs in;
  in.t = kT;
  in.measurement_valid = mode != Mode::kInit;
  in.controller_alive = true;
  in.requests_fresh = true;
  return in;
}

std::optional<CommandKind> kind_of(Event e) {
  for (int k = 0; k < kCommandKindCount; ++k) {
    if (command_event(static_cast<CommandKind>(k)) == e) return static_cast<CommandKind>(k);
  }
  return std::nullopt;
}

TEST(TransitionTable, EveryRowFiresAsDeclared) {
  for (std::size_t i = 0; i < kTransitions.size(); ++i) {
    const Transition& row = kTransitions[i];
    SCOPED_TRACE("row " + std::to_string(i + 1) + ": " + std::string(to_string(row.from)) + " + " +
                 std::string(to_string(row.event)));
    const MachineState s = state_in(row.from);
    MachineInputs in = quiet(row.from);
    switch (row.event) {
      case Event::kMeasurementLost: in.measurement_valid = false; break;
      case Event::kControllerLost: in.controller_alive = false; break;
      case Event::kRequestsMissedFault: in.missed = MissEscalation::kFault; break;
      case Event::kRequestsMissedHold: in.missed = MissEscalation::kHold; break;
      case Event::kMeasurementValid: in.measurement_valid = true; break;
      default: break;
    }
    if (row.guard == Guard::kMeasurementValid) in.measurement_valid = true;
    if (row.guard == Guard::kMeasurementInvalid) in.measurement_valid = false;
    const auto kind = kind_of(row.event);
    const bool scheduled = row.guard == Guard::kScheduledSwitch;
    if (kind) {
      in.command = ModeCommand{41, *kind, row.guard == Guard::kKnownLaw || scheduled ? "drc" : "", {},
                               scheduled};
    }

    // auto_run at kT: seen from the start with a window reaching past it, joined late without.
    const RunJoin join{kT, row.guard == Guard::kSeenFromStart ? 2 * kT : kT / 2};
    const MachineStep ms = row.event == Event::kForceRun  ? force_run(s, "pid", kT)
                           : row.event == Event::kAutoRun ? auto_run(s, "pid", join)
                                                          : step(s, in);
    ASSERT_EQ(ms.fired, std::vector<std::size_t>{i});
    EXPECT_EQ(ms.next.mode, row.to);
    if (kind) {
      ASSERT_TRUE(ms.ack.has_value());
      EXPECT_TRUE(ms.ack->accepted) << ms.ack->reason;
      EXPECT_EQ(ms.ack->request_id, 41u);
      EXPECT_EQ(ms.ack->mode_after, row.to);
      EXPECT_FALSE(ms.ack->reason.empty());
    } else {
      EXPECT_FALSE(ms.ack.has_value());
    }
    EXPECT_EQ(ms.next.latched.has_value(), is_latched(row.to));
    switch (row.action) {
      case Action::kLatchFault:
      case Action::kLatchEstop:
        ASSERT_TRUE(ms.new_fault.has_value());
        EXPECT_EQ(ms.new_fault->t, kT);
        EXPECT_NE(ms.new_fault->detail.find("at t=12.345 s"), std::string::npos) << ms.new_fault->detail;
        EXPECT_EQ(ms.entered_safe_state, row.action == Action::kLatchFault);
        break;
      case Action::kClearLatch:
        EXPECT_FALSE(ms.next.latched.has_value());
        EXPECT_NE(ms.ack->reason.find("cleared ("), std::string::npos) << ms.ack->reason;
        break;
      case Action::kRecordLaw: EXPECT_EQ(ms.next.active_law, "drc"); break;
      case Action::kPassRequests:
        EXPECT_TRUE(ms.started_running);
        EXPECT_EQ(ms.next.active_law,
                  row.event == Event::kForceRun || row.event == Event::kAutoRun ? "pid" : "narc");
        break;
      case Action::kEnterSafeState: EXPECT_TRUE(ms.entered_safe_state); break;
      case Action::kNone:
        EXPECT_EQ(ms.next.mode, row.from);
        EXPECT_EQ(ms.next.mode_reason, s.mode_reason);
        break;
      case Action::kValveNull:
        EXPECT_FALSE(ms.entered_safe_state);
        EXPECT_FALSE(ms.started_running);
        break;
    }
    if (row.action != Action::kNone && row.action != Action::kRecordLaw) {
      EXPECT_NE(ms.next.mode_reason.find("at t=12.345 s"), std::string::npos) << ms.next.mode_reason;
    }
  }
}

TEST(TransitionTable, NoTwoRowsShareModeEventAndGuard) {
  std::set<std::tuple<Mode, Event, Guard>> seen;
  for (const Transition& row : kTransitions) {
    EXPECT_TRUE(seen.insert({row.from, row.event, row.guard}).second)
        << to_string(row.from) << " + " << to_string(row.event);
  }
}

TEST(TransitionTable, EmergencyStopIsAcceptedInEveryMode) {
  for (int m = 0; m < kModeCount; ++m) {
    const Mode mode = static_cast<Mode>(m);
    MachineInputs in = quiet(mode);
    in.command = ModeCommand{7, CommandKind::kEstop, "", {}};
    const MachineStep ms = step(state_in(mode), in);
    ASSERT_TRUE(ms.ack.has_value());
    EXPECT_TRUE(ms.ack->accepted) << to_string(mode);
    EXPECT_EQ(ms.next.mode, Mode::kEstop);
  }
}

// Issue 11: the fault record of an estop carries the command's sender (the
// supervisor takes it as data), a condition's fault none.
TEST(TransitionTable, AnEstopRecordCarriesItsSenderAConditionNone) {
  MachineInputs in = quiet(Mode::kRunning);
  in.command = ModeCommand{7, CommandKind::kEstop, "", CommandSender{"ehsctl@7", "p (ehsctl)"}};
  const MachineStep ms = step(state_in(Mode::kRunning), in);
  ASSERT_TRUE(ms.new_fault.has_value());
  EXPECT_EQ(ms.new_fault->sender.client, "ehsctl@7");
  EXPECT_EQ(ms.new_fault->sender.participant, "p (ehsctl)");
  ASSERT_TRUE(ms.next.latched.has_value());
  EXPECT_EQ(ms.next.latched->sender.client, "ehsctl@7");
  MachineInputs lost = quiet(Mode::kRunning);
  lost.controller_alive = false;
  lost.command = ModeCommand{8, CommandKind::kHold, "", CommandSender{"ehsctl@8", "q"}};
  const MachineStep fault = step(state_in(Mode::kRunning), lost);
  ASSERT_TRUE(fault.new_fault.has_value());
  EXPECT_TRUE(fault.new_fault->sender.empty());
}

TEST(CommandSender, DescribesWhatIsKnown) {
  EXPECT_EQ(describe(CommandSender{}), "");
  EXPECT_EQ(describe(CommandSender{"ehsctl@1", "0a (ehsctl)"}), "ehsctl@1, participant 0a (ehsctl)");
  EXPECT_EQ(describe(CommandSender{"", "0a (x)"}), "unnamed client, participant 0a (x)");
  EXPECT_EQ(describe(CommandSender{"ehsctl@1", ""}), "ehsctl@1, participant unknown");
}

struct Rejection {
  Mode mode;
  CommandKind kind;
  std::string reason;
};

const char* const kInitHint = "no valid plant measurement yet (mode INIT); check that the plant publishes sensor samples";

const std::vector<Rejection>& expected_rejections() {
  static const std::vector<Rejection> r = {
      {Mode::kInit, CommandKind::kArm, std::string("cannot arm: ") + kInitHint},
      {Mode::kInit, CommandKind::kStart, std::string("cannot start: ") + kInitHint},
      {Mode::kInit, CommandKind::kHold, std::string("cannot hold: ") + kInitHint},
      {Mode::kInit, CommandKind::kReset, "cannot reset: nothing is latched (mode INIT)"},
      {Mode::kStandby, CommandKind::kStart, "cannot start: not armed (mode STANDBY); arm first"},
      {Mode::kStandby, CommandKind::kHold,
       "cannot hold: not running (mode STANDBY); hold pauses a running rig, start first"},
      {Mode::kStandby, CommandKind::kReset, "cannot reset: nothing is latched (mode STANDBY)"},
      {Mode::kArmed, CommandKind::kHold,
       "cannot hold: not running (mode ARMED); hold pauses a running rig, start first"},
      {Mode::kArmed, CommandKind::kReset, "cannot reset: nothing is latched (mode ARMED)"},
      {Mode::kRunning, CommandKind::kArm,
       "cannot arm: already past arming (mode RUNNING); stop first to re-arm"},
      {Mode::kRunning, CommandKind::kReset, "cannot reset: nothing is latched (mode RUNNING)"},
      {Mode::kHold, CommandKind::kArm,
       "cannot arm: already past arming (mode HOLD); start resumes, stop disarms"},
      {Mode::kHold, CommandKind::kReset, "cannot reset: nothing is latched (mode HOLD)"},
      {Mode::kFault, CommandKind::kArm,
       "cannot arm: fault latched (controller lost at t=3.000 s); reset first"},
      {Mode::kFault, CommandKind::kStart,
       "cannot start: fault latched (controller lost at t=3.000 s); reset first"},
      {Mode::kFault, CommandKind::kHold,
       "cannot hold: fault latched (controller lost at t=3.000 s); reset first"},
      {Mode::kFault, CommandKind::kStop,
       "cannot stop: fault latched (controller lost at t=3.000 s); reset first"},
      {Mode::kEstop, CommandKind::kArm,
       "cannot arm: emergency stop latched (emergency stop (request 1) at t=3.000 s); reset first"},
      {Mode::kEstop, CommandKind::kStart,
       "cannot start: emergency stop latched (emergency stop (request 1) at t=3.000 s); reset first"},
      {Mode::kEstop, CommandKind::kHold,
       "cannot hold: emergency stop latched (emergency stop (request 1) at t=3.000 s); reset first"},
      {Mode::kEstop, CommandKind::kStop,
       "cannot stop: emergency stop latched (emergency stop (request 1) at t=3.000 s); reset first"},
      {Mode::kEstop, CommandKind::kSwitchLaw,
       "cannot switch to 'drc': emergency stop latched (emergency stop (request 1) at t=3.000 s); "
       "reset first"},
  };
  return r;
}

TEST(TransitionTable, CommandsWithoutARowAreRejectedWithTheirReason) {
  for (const Rejection& r : expected_rejections()) {
    SCOPED_TRACE(std::string(to_string(r.mode)) + " + " + std::string(to_string(r.kind)));
    const MachineState s = state_in(r.mode);
    MachineInputs in = quiet(r.mode);
    in.command = ModeCommand{9, r.kind, "drc", {}};
    const MachineStep ms = step(s, in);
    ASSERT_TRUE(ms.ack.has_value());
    EXPECT_FALSE(ms.ack->accepted);
    EXPECT_EQ(ms.ack->reason, r.reason);
    EXPECT_EQ(ms.ack->request_id, 9u);
    EXPECT_EQ(ms.next.mode, r.mode);  // a rejected command changes nothing
    EXPECT_EQ(ms.ack->mode_after, r.mode);
    EXPECT_TRUE(ms.fired.empty());
  }
}

// Every (mode, command) pair is either in the table or in the list above, so a
// table edit cannot leave a pair without a tested answer. A row only for the
// scenario's scheduled switch (Guard::kScheduledSwitch) leaves an operator's
// command of that pair rejected, so the pair stays in the list.
TEST(TransitionTable, EveryModeCommandPairHasARowOrATestedRejection) {
  for (int m = 0; m < kModeCount; ++m) {
    for (int k = 0; k < kCommandKindCount; ++k) {
      const Mode mode = static_cast<Mode>(m);
      const CommandKind kind = static_cast<CommandKind>(k);
      bool has_row = false;
      for (const Transition& row : kTransitions) {
        has_row = has_row || (row.from == mode && row.event == command_event(kind) &&
                              row.guard != Guard::kScheduledSwitch);
      }
      int listed = 0;
      for (const Rejection& r : expected_rejections()) listed += (r.mode == mode && r.kind == kind);
      EXPECT_EQ(has_row ? 0 : 1, listed) << to_string(mode) << " + " << to_string(kind);
    }
  }
}

TEST(TransitionTable, StartNeedsFreshRequestsFromALiveController) {
  for (Mode mode : {Mode::kArmed, Mode::kHold}) {
    MachineInputs in = quiet(mode);
    in.requests_fresh = false;
    in.requests_detail = "no valid valve request within 1500 us of t=12.345 s (none received yet)";
    in.command = ModeCommand{3, CommandKind::kStart, "", {}};
    MachineStep ms = step(state_in(mode), in);
    ASSERT_TRUE(ms.ack.has_value());
    EXPECT_FALSE(ms.ack->accepted);
    EXPECT_EQ(ms.ack->reason,
              "cannot start: no valid valve request within 1500 us of t=12.345 s (none received "
              "yet); check that the controller is running and publishing valve requests");
    EXPECT_EQ(ms.next.mode, mode);

    in.requests_fresh = true;
    in.controller_alive = false;
    ms = step(state_in(mode), in);
    EXPECT_FALSE(ms.ack->accepted);
    EXPECT_EQ(ms.ack->reason,
              "cannot start: controller lost; check that the controller is running and publishing "
              "valve requests");
  }
}

TEST(TransitionTable, SwitchToAnUnknownLawIsRejectedWithTheKnownOnes) {
  MachineInputs in = quiet(Mode::kRunning);
  in.command = ModeCommand{5, CommandKind::kSwitchLaw, "lqr", {}};
  const MachineStep ms = step(state_in(Mode::kRunning), in);
  ASSERT_TRUE(ms.ack.has_value());
  EXPECT_FALSE(ms.ack->accepted);
  EXPECT_EQ(ms.ack->reason, "cannot switch to 'lqr': unknown law (known: pid, drc, narc)");
  EXPECT_EQ(ms.next.active_law, "narc");

  const std::vector<std::string> mine = {"pid", "lqr"};
  in.known_laws = &mine;
  EXPECT_TRUE(step(state_in(Mode::kRunning), in).ack->accepted);
}

TEST(TransitionTable, ConditionsApplyBeforeTheCommand) {
  // The controller is lost in the same step as a start: the fault wins and the
  // start is told why.
  MachineInputs in = quiet(Mode::kRunning);
  in.controller_alive = false;
  in.command = ModeCommand{8, CommandKind::kStart, "", {}};
  const MachineStep ms = step(state_in(Mode::kRunning), in);
  EXPECT_EQ(ms.next.mode, Mode::kFault);
  ASSERT_TRUE(ms.ack.has_value());
  EXPECT_FALSE(ms.ack->accepted);
  EXPECT_EQ(ms.ack->reason, "cannot start: fault latched (controller lost at t=12.345 s); reset first");
}

TEST(TransitionTable, ForceRunOnlyFromInit) {
  EXPECT_THROW(force_run(state_in(Mode::kStandby), "pid", 0.0), std::logic_error);
}

TEST(TransitionTable, AutoRunOnlyFromInit) {
  for (Mode mode : {Mode::kStandby, Mode::kArmed, Mode::kRunning, Mode::kHold, Mode::kFault,
                    Mode::kEstop}) {
    EXPECT_THROW(auto_run(state_in(mode), "pid", RunJoin{0.0, 0.1}), std::logic_error)
        << to_string(mode);
    EXPECT_THROW(auto_run(state_in(mode), "pid", RunJoin{kT, 0.1}), std::logic_error)
        << to_string(mode);
  }
}

// Row "INIT + auto_run(LAW), first sample within the join window": RUNNING
// with the controller's law, as ehs-sim.
TEST(TransitionTable, AutoRunFromTheStartOfTheRunRuns) {
  const MachineStep ms = auto_run(state_in(Mode::kInit), "pid", RunJoin{0.0, 0.1});
  EXPECT_EQ(ms.next.mode, Mode::kRunning);
  EXPECT_EQ(ms.next.active_law, "pid");
  EXPECT_TRUE(ms.started_running);
  EXPECT_EQ(ms.next.mode_reason, "auto-run with pid from the start of the run at t=0.000 s");
  // The window is inclusive: a first sample exactly at its end is the start.
  EXPECT_EQ(auto_run(state_in(Mode::kInit), "pid", RunJoin{0.1, 0.1}).next.mode, Mode::kRunning);
}

// Row "INIT + auto_run(LAW), first sample past the join window": STANDBY,
// valve null, a reason that says what to do, the law untouched; only arm and
// start take it to RUNNING.
TEST(TransitionTable, AutoRunAfterJoiningARunningLoopWaitsInStandby) {
  MachineStep ms = auto_run(state_in(Mode::kInit), "pid", RunJoin{kT, 0.1});
  EXPECT_EQ(ms.next.mode, Mode::kStandby);
  EXPECT_FALSE(ms.started_running);
  EXPECT_FALSE(ms.entered_safe_state);
  EXPECT_EQ(ms.next.active_law, "narc");
  EXPECT_EQ(ms.next.mode_reason, "joined a running loop at t=12.345 s; arm and start with ehsctl");
  EXPECT_EQ(auto_run(state_in(Mode::kInit), "pid", RunJoin{0.1001, 0.1}).next.mode,
            Mode::kStandby);
  EXPECT_EQ(auto_run(state_in(Mode::kInit), "pid", RunJoin{0.001, 0.0}).next.mode,
            Mode::kStandby);  // window 0: only a first sample at t = 0 auto-runs

  // Fresh requests alone change nothing; arm then start do.
  MachineInputs in = quiet(Mode::kStandby);
  MachineStep idle = step(ms.next, in);
  EXPECT_EQ(idle.next.mode, Mode::kStandby);
  EXPECT_TRUE(idle.fired.empty());
  in.command = ModeCommand{1, CommandKind::kArm, "", {}};
  ms = step(ms.next, in);
  EXPECT_EQ(ms.next.mode, Mode::kArmed);
  in.command = ModeCommand{2, CommandKind::kStart, "", {}};
  ms = step(ms.next, in);
  EXPECT_EQ(ms.next.mode, Mode::kRunning);
  EXPECT_TRUE(ms.started_running);
}

TEST(TransitionTable, DocsQuoteTheDeclaredTable) {
  const std::string path = std::string(EHS_SOURCE_DIR) + "/docs/supervisor.md";
  std::ifstream f(path);
  ASSERT_TRUE(f) << "cannot open " << path;
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find(transition_table_markdown()), std::string::npos)
      << "docs/supervisor.md does not contain the table; paste this:\n"
      << transition_table_markdown();
}

TEST(TransitionTable, ModeAndCommandNamesRoundTrip) {
  for (int k = 0; k < kCommandKindCount; ++k) {
    const auto kind = static_cast<CommandKind>(k);
    EXPECT_EQ(parse_command_kind(to_string(kind)), kind);
  }
  EXPECT_FALSE(parse_command_kind("launch").has_value());
  EXPECT_EQ(to_string(Mode::kEstop), "ESTOP");
  EXPECT_EQ(static_cast<int>(Mode::kEstop), 6);  // = MODE_ESTOP in idl/ehs_topics.idl
  EXPECT_EQ(static_cast<int>(CommandKind::kSwitchLaw), 6);  // = MODE_CMD_SWITCH_LAW
}

}  // namespace
}  // namespace ehs::supervisor
