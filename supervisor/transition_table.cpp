#include "supervisor/transition_table.h"

#include <sstream>

namespace ehs::supervisor {

std::string_view to_string(Event event) {
  switch (event) {
    case Event::kMeasurementLost: return "measurement lost";
    case Event::kControllerLost: return "controller lost";
    case Event::kRequestsMissedFault: return "requests missed (escalation FAULT)";
    case Event::kRequestsMissedHold: return "requests missed (escalation HOLD)";
    case Event::kMeasurementValid: return "measurement valid";
    case Event::kArm: return "`arm`";
    case Event::kStart: return "`start`";
    case Event::kHold: return "`hold`";
    case Event::kStop: return "`stop`";
    case Event::kEstop: return "`estop`";
    case Event::kReset: return "`reset`";
    case Event::kSwitchLaw: return "`switch LAW`";
    case Event::kForceRun: return "force_running(LAW)";
    case Event::kAutoRun: return "auto_run(LAW)";
  }
  return "?";
}

std::string_view to_string(Guard guard) {
  switch (guard) {
    case Guard::kNone: return "-";
    case Guard::kMeasurementValid: return "measurement valid";
    case Guard::kMeasurementInvalid: return "no valid measurement";
    case Guard::kRequestsFresh: return "controller alive, fresh valid request";
    case Guard::kKnownLaw: return "LAW is a known law";
    case Guard::kSeenFromStart: return "first sample within the join window";
    case Guard::kJoinedRunningLoop: return "first sample past the join window";
    case Guard::kScheduledSwitch: return "the scenario's scheduled switch, LAW known";
  }
  return "?";
}

std::string_view to_string(Action action) {
  switch (action) {
    case Action::kNone: return "none (already satisfied)";
    case Action::kValveNull: return "valve null";
    case Action::kPassRequests: return "restart miss count, pass requests";
    case Action::kEnterSafeState: return "capture hold position, safe state";
    case Action::kLatchFault: return "latch cause and time, safe state";
    case Action::kLatchEstop: return "latch estop, valve null";
    case Action::kClearLatch: return "clear latch, valve null";
    case Action::kRecordLaw: return "record active law";
  }
  return "?";
}

std::string transition_table_markdown() {
  std::ostringstream os;
  os << "| # | From | Event | Guard | To | Action |\n";
  os << "|---|---|---|---|---|---|\n";
  int row = 1;
  for (const Transition& t : kTransitions) {
    os << "| " << row++ << " | " << to_string(t.from) << " | " << to_string(t.event) << " | "
       << to_string(t.guard) << " | " << to_string(t.to) << " | " << to_string(t.action) << " |\n";
  }
  return os.str();
}

}  // namespace ehs::supervisor
