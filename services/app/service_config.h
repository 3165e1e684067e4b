#pragma once
// The configure step of every rig program: load and validate every file
// before joining the DDS domain (errors name file, line, field and value, and
// the program exits kExitConfig). ehs-rig uses the same functions for the
// files it hands its services.

#include <string>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_rig.pb.h"
#include "services/app/service_options.h"
#include "services/nodes/loop_settings.h"

namespace ehs::services {

// The rig config as given: the file, then the --domain and --qos overrides,
// and the QoS profile file readable.
struct RigSetup {
  config::RigConfig rig;
  std::string rig_path;  // resolved
  std::string qos_file;  // resolved
};
RigSetup configure_rig(const std::string& rig_file, int domain, const std::string& qos);

// The scenario with its gains preset ("" = none) and the noise switch.
config::Scenario configure_scenario(const std::string& scenario_file, const std::string& gains,
                                    bool noise);

struct ServiceConfig {
  config::Scenario scenario;
  config::RigConfig rig;
  std::string qos_file;  // resolved
  LoopSettings settings;
};

// All of the above for one service; throws config::ConfigError.
ServiceConfig configure_service(const ServiceOptions& o);

}  // namespace ehs::services
