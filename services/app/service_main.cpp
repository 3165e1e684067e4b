#include "services/app/service_main.h"

#include <exception>
#include <stdexcept>
#include <string>

#include "services/app/cpu_affinity.h"
#include "services/app/cpu_wakeup_latency.h"
#include "services/app/exit_codes.h"
#include "services/app/log_line.h"
#include "services/app/realtime_priority.h"
#include "services/pubsub/security_settings.h"
#include "services/app/stop_signal.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

int service_main(const ServiceProgram& program, int argc, char** argv) {
  const char* name = program.name;
  CLI::App app{std::string(name) + ": one process of the distributed EHS rig (docs/distributed-rig.md)"};
  ServiceOptions o;
  add_service_options(app, o, program.options);
  if (program.add_options) program.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a clean exit; a bad option or value is a refused configuration.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    log_line(name, std::string("configuration error: ") + e.what());
    return kExitConfig;
  }
  install_stop_signals();
  ServiceConfig c;
  try {
    c = configure_service(o);
    // The key material too, so a bad file is named (Fast DDS would only
    // say "Cannot create participant due to initialization error").
    if (c.rig.security().enabled()) check_security_material(c.rig, name);
    // Before any thread exists, so all of them inherit it; before joining
    // the domain (and before the program's own configure creates any file).
    const std::string pinned = apply_cpu_affinity(c.rig, name);
    if (!pinned.empty()) throw std::invalid_argument(pinned);
    if (program.configure) program.configure(o, c);
  } catch (const std::exception& e) {
    log_line(name, std::string("configuration error: ") + e.what());
    return kExitConfig;
  }
  try {
    apply_realtime_priority(c.rig, name);
    const CpuWakeupLatencyRequest wakeup(c.rig.cpu_wakeup_latency_us());
    if (!wakeup.error().empty()) {
      log_line(name, "CPU wake-up latency request refused (" + wakeup.error() +
                         "); idle CPUs keep their default states");
    }
    return program.run(o, c);
  } catch (const DdsError& e) {
    log_line(name, std::string("DDS: ") + e.what());
    return kExitMiddleware;
  } catch (const std::exception& e) {
    log_line(name, e.what());
    return kExitFailure;
  }
}

}  // namespace ehs::services
