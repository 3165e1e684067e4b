#pragma once
// Why a latched mode (FAULT, ESTOP) was entered, when, and (a command's
// latch: estop) who sent the command.

#include <cstdint>
#include <string>

#include "supervisor/command_sender.h"

namespace ehs::supervisor {

enum class FaultCause : std::uint8_t {
  kControllerLost,    // the controller's liveliness was lost while RUNNING
  kRequestsMissed,    // the miss policy escalated to FAULT
  kMeasurementLost,   // no valid plant measurement within the timeout
  kEmergencyStop,     // an estop command
  kPlantLost,         // the service's wall-clock watchdog: the plant stopped publishing
  kFilterLost,        // the same for the filter (the controller's input)
};

struct FaultRecord {
  FaultCause cause = FaultCause::kEmergencyStop;
  double t = 0.0;        // supervisor time at which it latched, s
  std::string detail;    // "controller lost at t=12.345 s"
  CommandSender sender;  // the command that latched it (estop); empty for a condition
};

}  // namespace ehs::supervisor
