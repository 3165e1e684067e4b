#pragma once
// Runs ehsctl against a rig on one domain, each call logged to its own file
// in the test's folder (the target defines EHSCTL_BIN).

#include <string>
#include <vector>

#include "integration_helpers.h"

namespace ehs::services::testing_support {

struct EhsctlRunner {
  std::string dir;
  std::string domain;
  std::string rig;
  int n = 0;
  Output operator()(std::vector<std::string> args, double timeout_s = 30) {
    std::vector<std::string> argv = {EHSCTL_BIN, "--domain", domain, "--rig", rig};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(argv, dir + "/ehsctl" + std::to_string(n++) + ".log", timeout_s);
  }
  Output status() { return (*this)({"--json", "status"}); }
};

}  // namespace ehs::services::testing_support
