#pragma once
// The supervisor's mode logic as a pure function: next = step(state, inputs),
// over the declared table of transition_table.h. No clock, no I/O, no limits:
// the Supervisor facade (supervisor.h) turns measurements and requests into the
// conditions below and the resulting mode into a valve command.
//
// Order within one step: conditions (in Event order), then the command. Every
// command is answered: accepted (the row that fired) or rejected with a reason
// a person can act on.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "supervisor/fault_record.h"
#include "supervisor/mode.h"
#include "supervisor/mode_command.h"
#include "supervisor/run_join.h"
#include "supervisor/transition_table.h"

namespace ehs::supervisor {

struct MachineState {
  Mode mode = Mode::kInit;
  std::string active_law;
  std::optional<FaultRecord> latched;  // set exactly in FAULT and ESTOP
  std::string mode_reason;             // why the current mode was entered, and when
};

enum class MissEscalation { kNone, kHold, kFault };

struct MachineInputs {
  double t = 0.0;                   // supervisor time, s
  bool measurement_valid = false;   // a valid plant measurement within the timeout
  bool controller_alive = true;
  // The service's wall-clock verdicts (SupervisorInput): when set, the cause
  // and text of measurement lost (plant_lost) or controller lost (filter_lost).
  std::string plant_lost;
  std::string filter_lost;
  bool requests_fresh = false;      // a valid request no older than max_age_s
  std::string requests_detail;      // why not fresh, e.g. "no valid valve request since t=1.000 s"
  MissEscalation missed = MissEscalation::kNone;
  std::string missed_detail;        // e.g. "20 consecutive valve requests missing or rejected"
  std::optional<ModeCommand> command;
  // Laws a switch may name; nullptr means built_in_laws().
  const std::vector<std::string>* known_laws = nullptr;
  // kAutoRun only: the first sensor sample was past the join window (RunJoin).
  bool joined_running_loop = false;
};

// What a step did besides changing the state.
struct MachineEffects {
  std::optional<CommandAck> ack;
  std::vector<std::size_t> fired;        // indices into kTransitions, in order
  bool entered_safe_state = false;       // a row with kEnterSafeState or kLatchFault fired
  bool started_running = false;          // a row with kPassRequests fired
  std::optional<FaultRecord> new_fault;  // latched in this step (fault or estop)
};

struct MachineStep : MachineEffects {
  MachineState next;
};

// Every law of controller/control_law_factory.h, by name.
const std::vector<std::string>& built_in_laws();

MachineStep step(const MachineState& state, const MachineInputs& in);

// step() in place: `state` becomes the next state. The state (and its strings)
// changes only when a row fires, so a step that fires none copies nothing:
// the Supervisor's steady RUNNING step uses this to stay allocation-free.
MachineEffects advance(MachineState& state, const MachineInputs& in);

// The kForceRun row (INIT -> RUNNING with `law`) for the in-process simulator.
// Throws std::logic_error when the table has no such row from state.mode.
MachineStep force_run(const MachineState& state, const std::string& law, double t);

// The kAutoRun rows, at t = join.first_sample_t: INIT -> RUNNING with `law`
// when join.from_start(), else INIT -> STANDBY with the valve null and the
// mode_reason "joined a running loop at t=12.345 s; arm and start with ehsctl".
// Throws std::logic_error when the table has no such row from state.mode.
MachineStep auto_run(const MachineState& state, const std::string& law, const RunJoin& join);

}  // namespace ehs::supervisor
