#pragma once
// One child process of the launcher: started with posix_spawn, polled without
// blocking, stopped with SIGTERM and, after a grace period, SIGKILL. Owns the
// process: the destructor kills and reaps it if it is still running.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace ehs::services {

class ChildProcess {
 public:
  // argv[0] is looked up in PATH unless it contains a slash. Throws
  // std::runtime_error if the program cannot be started.
  // stdout and stderr go to log_path when it is not empty.
  ChildProcess(std::string name, const std::vector<std::string>& argv,
               const std::string& log_path = "");
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }

  // Reaps the child if it has ended; true once it has.
  bool poll();
  bool running() { return !poll(); }
  // Raw wait status (valid once ended).
  int status() const { return status_; }
  bool exited_ok() const;
  // "exited with status 3", "killed by signal 9 (Killed)", "running".
  std::string describe() const;

  void signal(int sig) const;
  // SIGTERM, wait up to `grace`, then SIGKILL. Returns true if it ended by itself.
  bool stop(std::chrono::milliseconds grace);

 private:
  std::string name_;
  pid_t pid_ = -1;
  bool ended_ = false;
  int status_ = 0;
};

}  // namespace ehs::services
