#pragma once
// One child process of the launcher: started with fork/exec, polled without
// blocking, stopped with SIGTERM and, after a grace period, SIGKILL. Owns the
// process: the destructor kills and reaps it if it is still running.
//
// A child never outlives its parent: before exec it asks the
// kernel for SIGTERM when the thread that started it dies
// (PR_SET_PDEATHSIG), and exits at once if the parent already died between
// fork and that request (its parent pid is no longer the launcher's). The
// services stop cleanly on SIGTERM (safe state first). A child can also join
// a process group, so a guardian can signal the whole run at once
// (run_guardian.h).

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace ehs::services {

class ChildProcess {
 public:
  // The child stays in the parent's process group.
  static constexpr pid_t kSameGroup = -1;

  // argv[0] is looked up in PATH unless it contains a slash. Throws
  // std::runtime_error if the program cannot be started (fork fails, or exec
  // fails: the reason comes back from the child).
  // stdout and stderr go to log_path when it is not empty. process_group:
  // kSameGroup, or the id of an existing group to join.
  ChildProcess(std::string name, const std::vector<std::string>& argv,
               const std::string& log_path = "", pid_t process_group = kSameGroup);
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
