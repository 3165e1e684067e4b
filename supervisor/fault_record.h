#pragma once
// Why a latched mode (FAULT, ESTOP) was entered, and when.

#include <cstdint>
#include <string>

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
};

}  // namespace ehs::supervisor
