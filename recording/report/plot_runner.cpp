#include "recording/report/plot_runner.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace ehs::recording::report {

void run_plot_script(const PlotScript& plot, const std::vector<std::string>& args) {
  if (::access(plot.python.c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot run the plots: " + plot.python + " is not executable (" +
                             std::strerror(errno) + "); install python3-matplotlib (scripts/setup.sh)");
  }
  if (::access(plot.script.c_str(), R_OK) != 0) {
    throw std::runtime_error("cannot run the plots: script " + plot.script + ": " +
                             std::strerror(errno));
  }
  std::vector<std::string> all = {plot.python, plot.script};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, plot.python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    throw std::runtime_error("cannot start " + plot.python + ": " + std::strerror(rc));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  if (WIFEXITED(status)) {
    throw std::runtime_error("the plot script " + plot.script + " failed with exit status " +
                             std::to_string(WEXITSTATUS(status)));
  }
  throw std::runtime_error("the plot script " + plot.script + " was killed by signal " +
                           std::to_string(WTERMSIG(status)));
}

}  // namespace ehs::recording::report
