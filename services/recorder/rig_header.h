#pragma once
// The header of a rig recording: source EHS_RIG, the rig's clock, the full
// scenario of the run, the law, its nine parameters (nominal, projection box,
// and the truth of the simulated plant ehs-plant runs) and the writer's
// version and start time. No DDS; the caller reads the clock.

#include <cstdint>
#include <string>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_recording.pb.h"
#include "idl/ehs_rig.pb.h"

namespace ehs::services::recorder {

struct RigRunInfo {
  std::string software_version;
  std::int64_t start_time_unix_ns = 0;
  std::string law = "narc";
  std::string gains_preset;
  std::string label;  // empty = "<law> <scenario name> (rig)"
};

// Throws std::invalid_argument for an unknown law name.
recording::Header rig_header(const config::Scenario& scenario, const config::RigConfig& rig,
                             const RigRunInfo& info);

}  // namespace ehs::services::recorder
