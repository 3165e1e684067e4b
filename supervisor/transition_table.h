#pragma once
// The supervisor's declared transition table (docs/supervisor.md, generated
// from this table by transition_table_markdown() and checked by a test).
//
// Each step first applies the conditions, in the order of the Event enum
// (measurement lost, controller lost, requests missed, measurement valid), then
// at most one mode command. Conditions are levels: one without a row in the
// current mode is ignored. A command without a row (or whose guard fails) is
// rejected with a reason (mode_machine.h). The first row whose mode, event and
// guard match fires.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "supervisor/mode.h"

namespace ehs::supervisor {

enum class Event : std::uint8_t {
  // Conditions, evaluated every step.
  kMeasurementLost,      // no valid plant measurement within measurement_timeout_s
  kControllerLost,       // the service reports the controller's liveliness lost
  kRequestsMissedFault,  // the miss policy escalated, escalation = FAULT
  kRequestsMissedHold,   // the miss policy escalated, escalation = HOLD
  kMeasurementValid,     // a valid plant measurement within the timeout
  // Mode commands (one per step).
  kArm,
  kStart,
  kHold,
  kStop,
  kEstop,
  kReset,
  kSwitchLaw,
  // Supervisor::force_running(): the in-process simulator starts without commands.
  kForceRun,
  // Supervisor::auto_run(): the service's auto-run on its first valve request
  // (RigConfig.supervisor_auto_run), only for a run it saw from its start.
  kAutoRun,
};

enum class Guard : std::uint8_t {
  kNone,
  kMeasurementValid,    // a valid plant measurement within the timeout
  kMeasurementInvalid,  // none
  kRequestsFresh,       // controller alive and a valid request no older than max_age_s
  kKnownLaw,            // the law named by the command is in SupervisorConfig.law
  kSeenFromStart,       // the first sensor sample is within the join window of t = 0 (RunJoin)
  kJoinedRunningLoop,   // the first sensor sample is past it: the loop ran before this supervisor
  kScheduledSwitch,     // a scenario's scheduled switch to a known law (ModeCommand::scheduled)
};

enum class Action : std::uint8_t {
  kNone,            // nothing changes (the command was already satisfied)
  kValveNull,       // the valve gets 0 mA from this step on
  kPassRequests,    // restart the miss count; valid requests reach the valve
  kEnterSafeState,  // capture the hold position; the valve gets the safe state
  kLatchFault,      // latch the cause and time; the valve gets the safe state
  kLatchEstop,      // latch the estop; the valve gets 0 mA
  kClearLatch,      // forget the latched fault or estop; the valve gets 0 mA
  kRecordLaw,       // record the active law (the controller switches bumplessly)
};

struct Transition {
  Mode from;
  Event event;
  Guard guard;
  Mode to;
  Action action;
};

// clang-format off
inline constexpr std::array<Transition, 41> kTransitions = {{
  {Mode::kInit,    Event::kMeasurementValid,    Guard::kNone,               Mode::kStandby, Action::kValveNull},
  {Mode::kInit,    Event::kForceRun,            Guard::kNone,               Mode::kRunning, Action::kPassRequests},
  {Mode::kInit,    Event::kAutoRun,             Guard::kSeenFromStart,      Mode::kRunning, Action::kPassRequests},
  {Mode::kInit,    Event::kAutoRun,             Guard::kJoinedRunningLoop,  Mode::kStandby, Action::kValveNull},
  {Mode::kInit,    Event::kStop,                Guard::kNone,               Mode::kInit,    Action::kNone},
  {Mode::kInit,    Event::kEstop,               Guard::kNone,               Mode::kEstop,   Action::kLatchEstop},
  {Mode::kInit,    Event::kSwitchLaw,           Guard::kKnownLaw,           Mode::kInit,    Action::kRecordLaw},

  {Mode::kStandby, Event::kMeasurementLost,     Guard::kNone,               Mode::kInit,    Action::kValveNull},
  {Mode::kStandby, Event::kArm,                 Guard::kNone,               Mode::kArmed,   Action::kValveNull},
  {Mode::kStandby, Event::kStop,                Guard::kNone,               Mode::kStandby, Action::kNone},
  {Mode::kStandby, Event::kEstop,               Guard::kNone,               Mode::kEstop,   Action::kLatchEstop},
  {Mode::kStandby, Event::kSwitchLaw,           Guard::kKnownLaw,           Mode::kStandby, Action::kRecordLaw},

  {Mode::kArmed,   Event::kMeasurementLost,     Guard::kNone,               Mode::kFault,   Action::kLatchFault},
  {Mode::kArmed,   Event::kArm,                 Guard::kNone,               Mode::kArmed,   Action::kNone},
  {Mode::kArmed,   Event::kStart,               Guard::kRequestsFresh,      Mode::kRunning, Action::kPassRequests},
  {Mode::kArmed,   Event::kStop,                Guard::kNone,               Mode::kStandby, Action::kValveNull},
  {Mode::kArmed,   Event::kEstop,               Guard::kNone,               Mode::kEstop,   Action::kLatchEstop},
  {Mode::kArmed,   Event::kSwitchLaw,           Guard::kKnownLaw,           Mode::kArmed,   Action::kRecordLaw},

  {Mode::kRunning, Event::kMeasurementLost,     Guard::kNone,               Mode::kFault,   Action::kLatchFault},
  {Mode::kRunning, Event::kControllerLost,      Guard::kNone,               Mode::kFault,   Action::kLatchFault},
  {Mode::kRunning, Event::kRequestsMissedFault, Guard::kNone,               Mode::kFault,   Action::kLatchFault},
  {Mode::kRunning, Event::kRequestsMissedHold,  Guard::kNone,               Mode::kHold,    Action::kEnterSafeState},
  {Mode::kRunning, Event::kStart,               Guard::kNone,               Mode::kRunning, Action::kNone},
  {Mode::kRunning, Event::kHold,                Guard::kNone,               Mode::kHold,    Action::kEnterSafeState},
  {Mode::kRunning, Event::kStop,                Guard::kNone,               Mode::kStandby, Action::kValveNull},
  {Mode::kRunning, Event::kEstop,               Guard::kNone,               Mode::kEstop,   Action::kLatchEstop},
  {Mode::kRunning, Event::kSwitchLaw,           Guard::kKnownLaw,           Mode::kRunning, Action::kRecordLaw},

  {Mode::kHold,    Event::kMeasurementLost,     Guard::kNone,               Mode::kFault,   Action::kLatchFault},
  {Mode::kHold,    Event::kStart,               Guard::kRequestsFresh,      Mode::kRunning, Action::kPassRequests},
  {Mode::kHold,    Event::kHold,                Guard::kNone,               Mode::kHold,    Action::kNone},
  {Mode::kHold,    Event::kStop,                Guard::kNone,               Mode::kStandby, Action::kValveNull},
  {Mode::kHold,    Event::kEstop,               Guard::kNone,               Mode::kEstop,   Action::kLatchEstop},
  {Mode::kHold,    Event::kSwitchLaw,           Guard::kKnownLaw,           Mode::kHold,    Action::kRecordLaw},

  {Mode::kFault,   Event::kReset,               Guard::kMeasurementValid,   Mode::kStandby, Action::kClearLatch},
  {Mode::kFault,   Event::kReset,               Guard::kMeasurementInvalid, Mode::kInit,    Action::kClearLatch},
  {Mode::kFault,   Event::kEstop,               Guard::kNone,               Mode::kEstop,   Action::kLatchEstop},
  {Mode::kFault,   Event::kSwitchLaw,           Guard::kKnownLaw,           Mode::kFault,   Action::kRecordLaw},

  {Mode::kEstop,   Event::kReset,               Guard::kMeasurementValid,   Mode::kStandby, Action::kClearLatch},
  {Mode::kEstop,   Event::kReset,               Guard::kMeasurementInvalid, Mode::kInit,    Action::kClearLatch},
  {Mode::kEstop,   Event::kEstop,               Guard::kNone,               Mode::kEstop,   Action::kNone},
  {Mode::kEstop,   Event::kSwitchLaw,           Guard::kScheduledSwitch,    Mode::kEstop,   Action::kRecordLaw},
}};
// clang-format on

constexpr Event command_event(CommandKind kind) {
  switch (kind) {
    case CommandKind::kArm: return Event::kArm;
    case CommandKind::kStart: return Event::kStart;
    case CommandKind::kHold: return Event::kHold;
    case CommandKind::kStop: return Event::kStop;
    case CommandKind::kEstop: return Event::kEstop;
    case CommandKind::kReset: return Event::kReset;
    case CommandKind::kSwitchLaw: return Event::kSwitchLaw;
  }
  return Event::kStop;
}

constexpr bool is_command(Event e) { return e >= Event::kArm && e <= Event::kSwitchLaw; }

std::string_view to_string(Event event);
std::string_view to_string(Guard guard);
std::string_view to_string(Action action);

// The table as a Markdown table (docs/supervisor.md quotes it verbatim).
std::string transition_table_markdown();

}  // namespace ehs::supervisor
