#pragma once
// The processes of one rig run, as ehs-rig starts and stops them: each with
// its log file in the run's folder, stopped in the rig's order (services in
// start order, so the supervisor's safe state comes before its controller
// leaves; then the recorder, which records their final reports; the
// discovery server last).

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "services/launcher/child_process.h"

namespace ehs::services {

inline constexpr const char* kDiscoveryServer = "fast-discovery-server";

class RigProcesses {
 public:
  // process_group: the group every process joins (RunGuardian), or ChildProcess::kSameGroup.
  RigProcesses(std::string work_dir, bool verbose, pid_t process_group)
      : work_dir_(std::move(work_dir)), verbose_(verbose), process_group_(process_group) {}

  ChildProcess& start(const std::string& name, const std::vector<std::string>& argv);
  // The first process that has ended, other than `except`; nullptr while all run.
  ChildProcess* first_ended(const ChildProcess* except = nullptr);
  std::vector<ChildProcess*> stop_order();
  // SIGTERM (then SIGKILL after the grace) to every process, in stop order.
  void stop_all(std::chrono::milliseconds grace);
  // The last lines of a process's log, indented, for a failure message.
  std::string log_tail(const std::string& name) const;
  void say(const std::string& text) const;

 private:
  std::string work_dir_;
  bool verbose_;
  pid_t process_group_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
};

}  // namespace ehs::services
