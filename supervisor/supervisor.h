#pragma once
// The supervisor: the last writer before the valve. The services
// (ehs-supervisor) and the in-process simulator call step() once per sample;
// nothing any other participant sends can make its output exceed the current
// limit or drive the piston past the soft stroke limits (docs/supervisor.md).
//
// One step:
//   1. validate the measurement (MeasurementMonitor) and the request
//      (RequestValidator), counting rejections by reason;
//   2. while RUNNING, count misses (MissMonitor);
//   3. run the mode machine (mode_machine.h: conditions, then the command);
//   4. choose the command by mode: 0 mA when idle, the request (or the held
//      one) when RUNNING, the safe state in HOLD/FAULT or past the tolerated
//      misses, 0 mA in ESTOP;
//   5. limit it: slew rate (requests only), stroke, pressure, then saturation.
// With valid fresh requests while RUNNING and the default config, the output
// is saturate(u_request): a deterministic function of the inputs.
//
// Bumpless switching: a `switch` only records the active law and acknowledges
// it; the controller (controller/control_law.h, take_over) initialises the
// incoming law from the current state. Time is an argument: no clock is read.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idl/ehs_supervisor.pb.h"
#include "supervisor/current_saturation.h"
#include "supervisor/fallback_position_hold.h"
#include "supervisor/measurement_monitor.h"
#include "supervisor/miss_monitor.h"
#include "supervisor/mode_machine.h"
#include "supervisor/pressure_limiter.h"
#include "supervisor/request_validator.h"
#include "supervisor/slew_rate_limiter.h"
#include "supervisor/stroke_limiter.h"
#include "supervisor/supervisor_io.h"

namespace ehs::supervisor {

class Supervisor {
 public:
  // current_limit_ma: the valve saturation, ControllerConfig.current_limit_ma.
  // Throws config::ConfigError for a config outside its ranges or rules
  // (supervisor_config_check.h) and std::invalid_argument for a bad limit.
  explicit Supervisor(const config::SupervisorConfig& config, double current_limit_ma);

  // Throws std::invalid_argument when in.t is not finite or goes back in time
  // (a caller bug, never a property of the remote data).
  // The output lives in the Supervisor and is overwritten by the next step():
  // copy it to keep it. Reusing it is what keeps the steady step (RUNNING,
  // fresh requests, no command) free of allocations: its strings are copied
  // only in a step whose mode machine fired a row.
  const SupervisorOutput& step(const SupervisorInput& in);

  // For the in-process simulator: INIT -> RUNNING with `law`, without
  // commands. Throws std::invalid_argument for an unknown law and
  // std::logic_error when not in INIT.
  void force_running(std::string law);

  // For the service's auto-run (RigConfig.supervisor_auto_run): INIT ->
  // RUNNING with `law` when the supervisor saw the run from its start
  // (join.from_start()), else INIT -> STANDBY, valve null until arm and start
  // (mode_machine.h, auto_run). Returns the mode after it. Throws
  // std::invalid_argument for an unknown law or a non-finite join time, and
  // std::logic_error when not in INIT.
  Mode auto_run(std::string law, const RunJoin& join);

  // A new run of the plant (restarted: its time and seq begin at 0 again).
  // Forgets what belongs to the old run: the last step's time (so t may
  // start again at 0), the newest accepted request seq, the measurement, the
  // last valid request, the captured hold position (a position of the old
  // run: the safe state nulls the valve until one is captured again) and the
  // miss count. The mode and a latched fault stay: only reset leaves FAULT.
  void restart_plant();

  Mode mode() const { return state_.mode; }
  const MachineState& state() const { return state_; }
  const SupervisorCounters& counters() const { return out_.counters; }
  double current_limit_ma() const { return saturation_.limit_ma(); }

 private:
  LimitedValue limit_request(double u_ma, double dt_s);
  LimitedValue limit_safety(double u_ma);
  std::string requests_detail(double now) const;
  std::string misses_detail() const;

  config::SupervisorConfig config_;
  std::vector<std::string> laws_;
  CurrentSaturation saturation_;
  SlewRateLimiter slew_;
  StrokeLimiter stroke_;
  PressureLimiter pressure_;
  RequestValidator requests_;
  MeasurementMonitor measurement_;
  MissMonitor misses_;
  FallbackPositionHold fallback_;

  MachineState state_;
  std::optional<ValveRequest> last_valid_request_;
  std::optional<RequestRejection> last_rejection_;
  std::optional<double> hold_position_m_;  // captured on entering the safe state
  bool degraded_ = false;                  // RUNNING past the tolerated misses
  std::optional<double> last_t_;
  double last_u_ma_ = 0.0;

  SupervisorOutput out_;        // its counters are the ones counted, not a copy
  bool out_text_stale_ = true;  // state_'s strings changed since out_ copied them
};

}  // namespace ehs::supervisor
