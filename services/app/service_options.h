#pragma once
// The command line every rig service shares: the one place its options are
// declared. A program's own options (the recorder's --out, ...) go through
// ServiceProgram::add_options (service_main.h).

#include <string>

#include <CLI/CLI.hpp>

#include "controller/control_law_factory.h"

namespace ehs::services {

struct ServiceOptions {
  std::string scenario = "condition1_nominal.pbtxt";
  std::string gains;          // optional gains preset merged into the scenario
  bool noise = false;         // switch the standard sensor noise on
  std::string rig = "rig/lockstep.pbtxt";
  int domain = -1;            // overrides the rig config's domain_id when >= 0
  std::string qos;            // overrides the rig config's qos_profile_file
  double duration_s = 0;      // wall-clock limit, 0 = none
  std::string trace_out;      // plant, controller: the run record for ehs-rig
  std::string law = control::default_law_name();   // controller (and the recorder's header)
  std::string health_file;    // touched while healthy (see ServiceReporter), "" = none
  std::string keystore;       // non-empty: DDS-Security on with this keystore (docs/security.md)
  std::string identity;       // overrides the rig config's security identity
};

// The options a program takes beyond the common ones.
struct OptionSet {
  bool trace = false;  // --trace-out
  bool law = false;    // --controller
};

void add_service_options(CLI::App& app, ServiceOptions& o, OptionSet which);

}  // namespace ehs::services
