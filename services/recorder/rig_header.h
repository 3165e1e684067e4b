#pragma once
// What a rig recording says about its run: source ehs-rig, the rig's clock,
// the law, its nine parameters (nominal, projection box, and the truth of the
// simulated plant ehs-plant runs), the writer's version and start time, and
// the scenario and rig configuration as attachments. No DDS; the caller reads
// the clock.

#include <cstdint>
#include <string>
#include <vector>

#include "controller/control_law_factory.h"
#include "idl/ehs_config.pb.h"
#include "idl/ehs_rig.pb.h"
#include "recording/run_info.h"

namespace ehs::services::recorder {

struct RigRunInfo {
  std::string software_version;
  std::int64_t start_time_unix_ns = 0;
  std::string law = control::default_law_name();
  std::string gains_preset;
  std::string label;  // empty = "<law> <scenario name> (rig)"
};

// Throws std::invalid_argument for an unknown law name.
recording::RunInfo rig_run_info(const config::Scenario& scenario, const config::RigConfig& rig,
                                const RigRunInfo& info);

// scenario.pbtxt, gains.pbtxt and rig.pbtxt, as Protobuf text.
std::vector<recording::ConfigFile> rig_files(const config::Scenario& scenario,
                                             const config::RigConfig& rig);

}  // namespace ehs::services::recorder
