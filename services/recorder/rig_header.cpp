#include "services/recorder/rig_header.h"

#include "recording/sim_recorder.h"

namespace ehs::services::recorder {

recording::Header rig_header(const config::Scenario& scenario, const config::RigConfig& rig,
                             const RigRunInfo& info) {
  recording::Header h;
  h.set_software_version(info.software_version);
  h.set_start_time_unix_ns(info.start_time_unix_ns);
  h.set_source(recording::EHS_RIG);
  h.set_clock(rig.clock() == config::RigConfig::LOCKSTEP ? recording::LOCKSTEP
                                                         : recording::REAL_TIME);
  *h.mutable_scenario() = scenario;
  h.set_controller(info.law);
  h.set_gains_preset(info.gains_preset);
  h.set_label(info.label.empty() ? info.law + " " + scenario.name() + " (rig)" : info.label);
  *h.mutable_parameters() = recording::parameter_set(scenario, info.law);
  return h;
}

}  // namespace ehs::services::recorder
