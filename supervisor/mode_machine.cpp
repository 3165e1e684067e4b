#include "supervisor/mode_machine.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>

#include "controller/control_law_factory.h"
#include "supervisor/time_text.h"

namespace ehs::supervisor {
namespace {

const std::vector<std::string>& laws_of(const MachineInputs& in) {
  return in.known_laws != nullptr ? *in.known_laws : built_in_laws();
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool guard_holds(Guard guard, const MachineInputs& in, const ModeCommand* cmd) {
  switch (guard) {
    case Guard::kNone: return true;
    case Guard::kMeasurementValid: return in.measurement_valid;
    case Guard::kMeasurementInvalid: return !in.measurement_valid;
    case Guard::kRequestsFresh: return in.controller_alive && in.requests_fresh;
    case Guard::kKnownLaw: {
      const auto& laws = laws_of(in);
      return cmd != nullptr && std::find(laws.begin(), laws.end(), cmd->law) != laws.end();
    }
    case Guard::kScheduledSwitch:
      return cmd != nullptr && cmd->scheduled && guard_holds(Guard::kKnownLaw, in, cmd);
    case Guard::kSeenFromStart: return !in.joined_running_loop;
    case Guard::kJoinedRunningLoop: return in.joined_running_loop;
  }
  return false;
}

struct Match {
  std::optional<std::size_t> index;  // the row that fires
  bool any_row = false;              // some row has this mode and event
  Guard failed_guard = Guard::kNone; // the guard of the last such row, when none fired
};

// The rows of each (mode, event), in table order, as a linked list built at
// compile time: find_row visits only those rows, in the order a full scan
// of kTransitions would, so the first match is the same row.
constexpr std::size_t kEventCount = static_cast<std::size_t>(Event::kAutoRun) + 1;
constexpr std::uint8_t kNoRow = 0xff;
static_assert(kTransitions.size() < kNoRow, "row indices must fit in std::uint8_t");

struct RowIndex {
  std::array<std::array<std::uint8_t, kEventCount>, static_cast<std::size_t>(kModeCount)> first{};
  std::array<std::uint8_t, kTransitions.size()> next{};
};

constexpr RowIndex make_row_index() {
  RowIndex ix;
  for (auto& by_event : ix.first) {
    for (auto& f : by_event) f = kNoRow;
  }
  // Backwards, so each row is pushed in front of the later rows of its pair.
  for (std::size_t i = kTransitions.size(); i-- > 0;) {
    const Transition& row = kTransitions[i];
    std::uint8_t& head =
        ix.first[static_cast<std::size_t>(row.from)][static_cast<std::size_t>(row.event)];
    ix.next[i] = head;
    head = static_cast<std::uint8_t>(i);
  }
  return ix;
}

constexpr RowIndex kRowIndex = make_row_index();

Match find_row(Mode mode, Event event, const MachineInputs& in, const ModeCommand* cmd) {
  Match m;
  for (std::size_t i = kRowIndex.first[static_cast<std::size_t>(mode)]
                                      [static_cast<std::size_t>(event)];
       i != kNoRow; i = kRowIndex.next[i]) {
    const Transition& row = kTransitions[i];
    m.any_row = true;
    if (guard_holds(row.guard, in, cmd)) {
      m.index = i;
      return m;
    }
    m.failed_guard = row.guard;
  }
  return m;
}

std::string by(const ModeCommand* cmd) {
  return cmd != nullptr ? " (request " + std::to_string(cmd->request_id) + ")" : "";
}

// What happened, for mode_reason and the fault record (the time is appended).
std::string event_text(Event event, const MachineInputs& in, const ModeCommand* cmd,
                       const std::string& forced_law) {
  switch (event) {
    case Event::kMeasurementLost:
      return in.plant_lost.empty() ? "plant measurement lost" : in.plant_lost;
    case Event::kControllerLost:
      return in.filter_lost.empty() ? "controller lost" : in.filter_lost;
    case Event::kRequestsMissedFault:
    case Event::kRequestsMissedHold:
      return in.missed_detail.empty() ? "valve requests missed" : in.missed_detail;
    case Event::kMeasurementValid: return "plant measurement valid";
    case Event::kArm: return "armed" + by(cmd);
    case Event::kStart: return "started" + by(cmd);
    case Event::kHold: return "hold requested" + by(cmd);
    case Event::kStop: return "stopped" + by(cmd);
    case Event::kEstop: return "emergency stop" + by(cmd);
    case Event::kReset: return "reset" + by(cmd);
    case Event::kSwitchLaw: return "switched to " + (cmd ? cmd->law : std::string()) + by(cmd);
    case Event::kForceRun: return "forced running with " + forced_law;
    case Event::kAutoRun:
      return in.joined_running_loop ? std::string("joined a running loop")
                                    : "auto-run with " + forced_law + " from the start of the run";
  }
  return "?";
}

FaultCause cause_of(Event event, const MachineInputs& in) {
  switch (event) {
    case Event::kControllerLost:
      return in.filter_lost.empty() ? FaultCause::kControllerLost : FaultCause::kFilterLost;
    case Event::kRequestsMissedFault: return FaultCause::kRequestsMissed;
    case Event::kMeasurementLost:
      return in.plant_lost.empty() ? FaultCause::kMeasurementLost : FaultCause::kPlantLost;
    default: return FaultCause::kEmergencyStop;
  }
}

// Applies row `index` to s; returns the text of an accepted ack.
std::string apply(MachineState& s, MachineEffects& out, std::size_t index, Event event,
                  const MachineInputs& in, const ModeCommand* cmd,
                  const std::string& forced_law = {}) {
  const Transition& row = kTransitions[index];
  out.fired.push_back(index);
  const std::string what = event_text(event, in, cmd, forced_law) + " at " + time_text(in.t);
  std::string ack_text;
  switch (row.action) {
    case Action::kNone:
      ack_text = "nothing to do: already " + std::string(to_string(s.mode));
      break;
    case Action::kValveNull:
      // A late joiner is told what to do: nothing moves until an operator acts.
      s.mode_reason = event == Event::kAutoRun ? what + "; arm and start with ehsctl" : what;
      ack_text = row.to == Mode::kArmed ? "armed; start when the controller publishes requests"
                                        : "stopped: valve null";
      break;
    case Action::kPassRequests:
      if (event == Event::kForceRun || event == Event::kAutoRun) s.active_law = forced_law;
      s.mode_reason = what;
      out.started_running = true;
      ack_text = "running with " + s.active_law;
      break;
    case Action::kEnterSafeState:
      s.mode_reason = what;
      out.entered_safe_state = true;
      ack_text = "holding: valve in the safe state; start resumes";
      break;
    case Action::kLatchFault:
    case Action::kLatchEstop: {
      const FaultRecord record{cause_of(event, in), in.t, what,
                               cmd != nullptr ? cmd->sender : CommandSender{}};
      s.latched = record;
      out.new_fault = record;
      s.mode_reason = what;
      out.entered_safe_state = row.action == Action::kLatchFault;
      ack_text = row.action == Action::kLatchEstop
                     ? "emergency stop latched: valve null; reset to clear"
                     : "fault latched: valve in the safe state; reset to clear";
      break;
    }
    case Action::kClearLatch: {
      const std::string cleared = s.latched ? s.latched->detail : std::string("nothing");
      s.latched.reset();
      s.mode_reason = what + " (cleared: " + cleared + ")";
      ack_text = "reset: cleared (" + cleared + "); " +
                 (row.to == Mode::kInit ? "waiting for a valid plant measurement, then arm and start"
                                        : "arm then start to resume");
      break;
    }
    case Action::kRecordLaw:
      s.active_law = cmd ? cmd->law : s.active_law;
      ack_text = "active law: " + s.active_law +
                 " (the controller initialises it from the current state)";
      break;
  }
  s.mode = row.to;
  return ack_text;
}

std::string latched_text(const MachineState& s) {
  const std::string detail = s.latched ? s.latched->detail : std::string("unknown cause");
  return (s.mode == Mode::kEstop ? "emergency stop latched (" : "fault latched (") + detail + ")";
}

// Why `cmd` cannot be executed in state `s`, and what to do instead.
std::string rejection(const MachineState& s, const ModeCommand& cmd, const MachineInputs& in,
                      const Match& m) {
  const std::string verb = std::string("cannot ") + std::string(to_string(cmd.kind)) +
                           (cmd.kind == CommandKind::kSwitchLaw ? " to '" + cmd.law + "'" : "");
  const std::string mode = std::string(to_string(s.mode));
  if (m.any_row) {
    if (m.failed_guard == Guard::kKnownLaw) {
      return verb + ": unknown law (known: " + join(laws_of(in)) + ")";
    }
    if (m.failed_guard == Guard::kRequestsFresh) {
      if (!in.filter_lost.empty()) {
        return verb + ": " + in.filter_lost + "; check that the filter is running";
      }
      const std::string why = !in.controller_alive ? "controller lost"
                              : in.requests_detail.empty() ? "no fresh valid valve request"
                                                           : in.requests_detail;
      return verb + ": " + why + "; check that the controller is running and publishing valve requests";
    }
  }
  if (is_latched(s.mode)) return verb + ": " + latched_text(s) + "; reset first";
  if (cmd.kind == CommandKind::kReset) return verb + ": nothing is latched (mode " + mode + ")";
  if (s.mode == Mode::kInit && !in.plant_lost.empty()) {
    return verb + ": " + in.plant_lost + " (mode INIT); check that the plant is running";
  }
  if (s.mode == Mode::kInit) {
    return verb + ": no valid plant measurement yet (mode INIT); check that the plant publishes sensor samples";
  }
  switch (cmd.kind) {
    case CommandKind::kStart: return verb + ": not armed (mode " + mode + "); arm first";
    case CommandKind::kHold:
      return verb + ": not running (mode " + mode + "); hold pauses a running rig, start first";
    case CommandKind::kArm:
      return verb + ": already past arming (mode " + mode + "); " +
             (s.mode == Mode::kHold ? "start resumes, stop disarms" : "stop first to re-arm");
    default: return verb + " in mode " + mode;
  }
}

}  // namespace

const std::vector<std::string>& built_in_laws() {
  static const std::vector<std::string> laws = control::control_law_names();
  return laws;
}

MachineStep step(const MachineState& state, const MachineInputs& in) {
  MachineStep out;
  out.next = state;
  static_cast<MachineEffects&>(out) = advance(out.next, in);
  return out;
}

MachineEffects advance(MachineState& state, const MachineInputs& in) {
  MachineEffects out;

  // Conditions first, in the order of the Event enum.
  Event conditions[4];
  int n = 0;
  if (!in.measurement_valid) conditions[n++] = Event::kMeasurementLost;
  if (!in.controller_alive) conditions[n++] = Event::kControllerLost;
  if (in.missed == MissEscalation::kFault) conditions[n++] = Event::kRequestsMissedFault;
  if (in.missed == MissEscalation::kHold) conditions[n++] = Event::kRequestsMissedHold;
  if (in.measurement_valid) conditions[n++] = Event::kMeasurementValid;
  for (int i = 0; i < n; ++i) {
    const Match m = find_row(state.mode, conditions[i], in, nullptr);
    if (m.index) apply(state, out, *m.index, conditions[i], in, nullptr);
  }

  if (in.command) {
    const ModeCommand& cmd = *in.command;
    const Event event = command_event(cmd.kind);
    const Match m = find_row(state.mode, event, in, &cmd);
    CommandAck ack;
    ack.request_id = cmd.request_id;
    ack.kind = cmd.kind;
    ack.t = in.t;
    if (m.index) {
      ack.accepted = true;
      ack.reason = apply(state, out, *m.index, event, in, &cmd);
    } else {
      ack.accepted = false;
      ack.reason = rejection(state, cmd, in, m);
    }
    ack.mode_after = state.mode;
    out.ack = std::move(ack);
  }
  return out;
}

MachineStep force_run(const MachineState& state, const std::string& law, double t) {
  MachineInputs in;
  in.t = t;
  const Match m = find_row(state.mode, Event::kForceRun, in, nullptr);
  if (!m.index) {
    throw std::logic_error("force_running: only possible from INIT (mode is " +
                           std::string(to_string(state.mode)) + ")");
  }
  MachineStep out;
  out.next = state;
  apply(out.next, out, *m.index, Event::kForceRun, in, nullptr, law);
  return out;
}

MachineStep auto_run(const MachineState& state, const std::string& law, const RunJoin& join) {
  MachineInputs in;
  in.t = join.first_sample_t;
  in.joined_running_loop = !join.from_start();
  const Match m = find_row(state.mode, Event::kAutoRun, in, nullptr);
  if (!m.index) {
    throw std::logic_error("auto_run: only possible from INIT (mode is " +
                           std::string(to_string(state.mode)) + ")");
  }
  MachineStep out;
  out.next = state;
  apply(out.next, out, *m.index, Event::kAutoRun, in, nullptr, law);
  return out;
}

}  // namespace ehs::supervisor
