#include "services/app/service_options.h"

#include "controller/control_law_factory.h"
#include "services/app/cli_checks.h"

namespace ehs::services {

void add_service_options(CLI::App& app, ServiceOptions& o, OptionSet which) {
  app.add_option("--scenario", o.scenario, "Scenario file (a path, or a name in configs/)")
      ->capture_default_str();
  app.add_option("--gains", o.gains, "Gains preset (stable, paper) or a ControllerConfig file");
  app.add_flag("--noise", o.noise, "Switch the standard sensor noise on");
  app.add_option("--rig", o.rig, "Rig config file (clock, transport, discovery, timing)")
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id (overrides the rig config)")
      ->check(domain_id_check());
  app.add_option("--qos", o.qos, "Fast DDS XML profile file (overrides the rig config)");
  app.add_option("--duration", o.duration_s, "Stop after this many wall-clock seconds (0 = never)")
      ->check(finite_range(0.0, kMaxWallTimeS));
  if (which.trace) {
    app.add_option("--trace-out", o.trace_out, "Write this process's run record (CSV) when done");
  }
  app.add_option("--health-file", o.health_file,
                 "Keep this file fresh while every input delivers (for container health checks)");
  app.add_option("--keystore", o.keystore,
                 "DDS-Security on, with this keystore (overrides the rig config; docs/security.md)");
  app.add_option("--identity", o.identity,
                 "DDS-Security identity in the keystore (default: the service's role)");
  if (which.law) {
    app.add_option("--controller", o.law, "Control law: " + control::known_law_names())
        ->capture_default_str()
        ->check(CLI::IsMember(control::control_law_names()));
  }
}

}  // namespace ehs::services
