#include "services/recorder/rig_header.h"

#include <google/protobuf/text_format.h>

#include "recording/sim_recorder.h"

namespace ehs::services::recorder {

recording::RunInfo rig_run_info(const config::Scenario& scenario, const config::RigConfig& rig,
                                const RigRunInfo& info) {
  recording::SimRunInfo sim;
  sim.software_version = info.software_version;
  sim.start_time_unix_ns = info.start_time_unix_ns;
  sim.gains_preset = info.gains_preset;
  sim.label = info.label.empty() ? info.law + " " + scenario.name() + " (rig)" : info.label;
  recording::RunInfo r = recording::sim_run_info(scenario, info.law, sim);  // checks the law
  r.source = recording::kSourceRig;
  r.clock = rig.clock() == config::RigConfig::LOCKSTEP ? recording::kClockLockstep
                                                       : recording::kClockRealTime;
  return r;
}

std::vector<recording::ConfigFile> rig_files(const config::Scenario& scenario,
                                             const config::RigConfig& rig) {
  std::vector<recording::ConfigFile> files = recording::scenario_files(scenario);
  std::string text;
  google::protobuf::TextFormat::PrintToString(rig, &text);
  files.push_back({recording::kRigAttachment, text});
  return files;
}

}  // namespace ehs::services::recorder
