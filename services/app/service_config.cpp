#include "services/app/service_config.h"

#include <unistd.h>

#include <utility>

#include "config/config_loader.h"
#include "services/app/rig_config.h"

namespace ehs::services {

RigSetup configure_rig(const std::string& rig_file, int domain, const std::string& qos) {
  RigSetup s;
  s.rig_path = config::resolve_config_path(rig_file);
  s.rig = load_rig_config(s.rig_path);
  if (domain >= 0) {
    s.rig.set_domain_id(static_cast<std::uint32_t>(domain));
    validate_rig_config(s.rig, "--domain");
  }
  if (!qos.empty()) s.rig.set_qos_profile_file(qos);
  s.qos_file = config::resolve_config_path(s.rig.qos_profile_file());
  if (access(s.qos_file.c_str(), R_OK) != 0) {
    throw config::ConfigError(s.qos_file, 0, "qos_profile_file", "cannot read the QoS profile file");
  }
  return s;
}

config::Scenario configure_scenario(const std::string& scenario_file, const std::string& gains,
                                    bool noise) {
  config::Scenario s = config::load_scenario(scenario_file);
  if (!gains.empty()) config::apply_gains_preset(config::gains_preset_file(gains), &s);
  if (noise) s.mutable_sensor()->set_noise_enabled(true);
  return s;
}

ServiceConfig configure_service(const ServiceOptions& o) {
  ServiceConfig c;
  c.scenario = configure_scenario(o.scenario, o.gains, o.noise);
  RigSetup rig = configure_rig(o.rig, o.domain, o.qos);
  if (!o.keystore.empty()) {
    rig.rig.mutable_security()->set_enabled(true);
    rig.rig.mutable_security()->set_keystore(o.keystore);
  }
  if (!o.identity.empty()) rig.rig.mutable_security()->set_identity(o.identity);
  check_rig_against_scenario(rig.rig, c.scenario, rig.rig_path);
  c.rig = std::move(rig.rig);
  c.qos_file = std::move(rig.qos_file);
  c.settings = make_loop_settings(c.scenario, c.rig);
  return c;
}

}  // namespace ehs::services
