#pragma once
// What the Supervisor facade (supervisor.h) takes and gives once per sample.

#include <cstdint>
#include <optional>
#include <string>

#include "plant_sim/sensor_sample.h"
#include "supervisor/command_source.h"
#include "supervisor/fault_record.h"
#include "supervisor/mode.h"
#include "supervisor/mode_command.h"
#include "supervisor/request_validator.h"
#include "supervisor/supervisor_counters.h"
#include "supervisor/valve_request.h"

namespace ehs::supervisor {

struct SupervisorInput {
  // The supervisor's now: plant time of this step, s (the sensor sample's time
  // in lockstep and in the in-process simulator). Finite, never decreasing.
  double t = 0.0;
  // The newest sensor sample received (may be the same sample again).
  std::optional<plant::SensorSample> measurement;
  // A valve request received since the previous step; pass each one once
  // (passing it again counts as a duplicate and a miss).
  std::optional<ValveRequest> request;
  // At most one mode command per step; queue the others for the next steps.
  std::optional<ModeCommand> command;
  // The service's verdict on the controller (DDS liveliness, its own watchdog).
  bool controller_alive = true;
  // The service's wall-clock verdicts (supervisor/loop_watchdog.h), empty when
  // none. plant_lost: the measurement counts as lost whatever plant time says;
  // filter_lost: the controller's input is gone, so the controller counts as
  // lost. The text is the latched fault's cause ("plant lost: ...").
  std::string plant_lost;
  std::string filter_lost;
};

struct SupervisorOutput {
  double t = 0.0;
  double u_ma = 0.0;            // valve command: finite, |u_ma| <= current limit
  double requested_u_ma = 0.0;  // the request it came from (kRequest, kHeldRequest), else 0
  bool limited = false;         // a limiter changed the command this step
  CommandSource source = CommandSource::kIdle;
  Mode mode = Mode::kInit;
  std::string active_law;
  std::optional<CommandAck> ack;                     // when this step handled a command
  std::optional<FaultRecord> new_fault;              // when a fault or estop latched this step
  std::optional<RequestRejection> request_rejected;  // when this step's request was rejected
  std::string fault_reason;     // the latched FAULT/ESTOP detail, else empty
  std::string mode_reason;      // why the current mode was entered, and when
  std::uint32_t consecutive_misses = 0;
  SupervisorCounters counters;
};

}  // namespace ehs::supervisor
