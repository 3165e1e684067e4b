#pragma once
// The one skeleton of every rig program (ehs-plant, ehs-filter,
// ehs-controller, ehs-supervisor, ehs-recorder):
//
//   configure   the command line (service_options.h; a bad option or value is
//               a configuration error too), every file loaded and validated
//               (service_config.h), then the program's own checks; any error
//               exits kExitConfig before the program joins the domain
//   prepare     CPUs pinned and memory locked before any thread exists
//   activate    the program's run(): join the domain, readers and writers,
//               report ACTIVE
//   run         run_service_loop (service_loop.h): until a stop signal
//               (stop_signal.h), --duration, the program's own end, a start-up
//               timeout or a cut-off
//   deactivate  the safe state where the program has one, final reports,
//               leave (finish_service); the exit code says how it ended
//
// A failure is mapped to the exit codes (exit_codes.h) with one line naming
// the program.

#include <functional>

#include <CLI/CLI.hpp>

#include "services/app/service_config.h"
#include "services/app/service_options.h"

namespace ehs::services {

struct ServiceProgram {
  const char* name = "";
  OptionSet options;
  // The program's own options, beside the common ones (optional).
  std::function<void(CLI::App&)> add_options;
  // The program's own configure checks, after the common ones (optional).
  // Throw to refuse; it may adjust the configuration it runs with.
  std::function<void(const ServiceOptions&, ServiceConfig&)> configure;
  // Activate, run, deactivate; returns the exit code.
  std::function<int(const ServiceOptions&, const ServiceConfig&)> run;
};

int service_main(const ServiceProgram& program, int argc, char** argv);

}  // namespace ehs::services
