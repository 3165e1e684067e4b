#include "services/launcher/work_dir.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace ehs::services {

std::string make_work_dir(const std::string& keep) {
  if (!keep.empty()) return keep;
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp ? tmp : "/tmp") + "/ehs-rig-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create " + pattern);
  return pattern;
}

void remove_work_dir(const std::string& dir) {
  for (const char* f : {"scenario.pbtxt", "rig.pbtxt", "plant.csv", "controller.csv",
                        "ehs-recorder.log", "ehs-plant.log", "ehs-filter.log", "ehs-controller.log",
                        "ehs-supervisor.log", "fast-discovery-server.log"}) {
    std::remove((dir + "/" + f).c_str());
  }
  rmdir(dir.c_str());
}

}  // namespace ehs::services
