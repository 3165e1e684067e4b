#pragma once
// Whether a supervisor saw the run from its start. Auto-run (the services'
// RigConfig.supervisor_auto_run, as ehs-sim) may take it straight to RUNNING
// only then: a supervisor that joins a loop already running (restarted after a
// crash, started by hand into a running rig) has not seen what the valve did
// before it and must wait for an operator's arm and start (docs/supervisor.md,
// "Start").

namespace ehs::supervisor {

struct RunJoin {
  // Plant time of the first sensor sample this supervisor received, s. Every
  // run starts at t = 0, and its sample 0 is re-sent until the chain answers
  // it, so a supervisor present at the start receives t = 0 first.
  double first_sample_t = 0.0;
  // RigTiming.auto_run_join_window_s: how late that first sample may be and
  // still count as the start (best-effort losses, clock of the first step).
  double join_window_s = 0.0;

  constexpr bool from_start() const { return first_sample_t <= join_window_s; }
};

}  // namespace ehs::supervisor
