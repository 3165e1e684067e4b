#pragma once
// Kills the controller of a running rig and collects what the survivors did.

#include <signal.h>

#include <algorithm>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "integration_helpers.h"
#include "services/app/trace_files.h"
#include "services/topics/command_source.h"
#include "services/nodes/plant_node.h"

namespace ehs::services::testing_support {

struct KillRun {
  Output rig;
  long controller_pid = -1;
  std::vector<PlantTraceRow> plant;
  std::string supervisor_log;
};

// Starts `ehs-rig run` with the given rig config text, waits until all four
// services are active plus `after_s`, kills the controller with SIGKILL and
// waits for the launcher to report it.
inline KillRun kill_controller(const std::string& rig_text, int domain, double duration_s,
                               double after_s) {
  KillRun r;
  const ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = scenario_file(dir, "condition1_nominal.pbtxt", duration_s);
  write_text(dir + "/rig.pbtxt", rig_text);
  const std::string log = dir + "/rig.log";
  ChildProcess rig("ehs-rig",
                   {bin("ehs-rig"), "run", scenario, "--rig", dir + "/rig.pbtxt", "--domain",
                    std::to_string(domain), "--keep", dir + "/run"},
                   log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (read_text(log).find("all four services active") == std::string::npos) {
    if (!rig.running() || std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "the rig did not come up:\n" << read_text(log);
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::string key = "started ehs-controller (pid ";
  const std::string text = read_text(log);
  r.controller_pid = std::stol(text.substr(text.find(key) + key.size()));
  std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
  ::kill(static_cast<pid_t>(r.controller_pid), SIGKILL);
  while (rig.running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.rig.exit_code = rig.poll() && WIFEXITED(rig.status()) ? WEXITSTATUS(rig.status()) : -1;
  r.rig.text = read_text(log);
  r.plant = read_plant_trace(dir + "/run/plant.csv");
  r.supervisor_log = read_text(dir + "/run/ehs-supervisor.log");
  return r;
}

// Checks the valve went to the safe state within `max_samples` of the last
// sample answered by the controller, and that from the supervisor's first
// safe command on it stayed there to the end of the run.
//
// The stretch judged is the last one: a loaded host can stall the whole
// chain for a few milliseconds before the kill (the plant then nulls the
// valve itself, and commands resume), which is not the kill. Two layers null
// the valve (both logged as COMMAND_SAFE_NULL): the supervisor, which
// answers the sample with a safe command (fresh), and, in real time, the
// plant's own driver after max_held_commands samples without a command or
// when the command writer's liveliness is lost (not fresh). On a starved
// host the plant's null can come first; the supervisor's last held commands
// (its miss policy holds the last request for max_missed_requests samples)
// may still reach the plant after it, until the supervisor's safe state.
inline void expect_safe_after_kill(const KillRun& r, std::size_t max_samples) {
  EXPECT_EQ(r.rig.exit_code, 1) << r.rig.text;
  EXPECT_NE(r.rig.text.find("ehs-controller (pid " + std::to_string(r.controller_pid) +
                            ") killed by signal 9"),
            std::string::npos)
      << r.rig.text;
  EXPECT_NE(r.supervisor_log.find("safe state: controller"), std::string::npos)
      << r.supervisor_log;
  ASSERT_FALSE(r.plant.empty());
  const auto safe = static_cast<std::uint32_t>(msg::COMMAND_SAFE_NULL);
  // The supervisor's safe state: the first fresh safe command after the last
  // request-sourced one.
  std::size_t last_request = 0;
  for (std::size_t k = 0; k < r.plant.size(); ++k) {
    if (r.plant[k].fresh && is_request_source(r.plant[k].source)) last_request = k;
  }
  std::size_t supervisor_safe = r.plant.size();
  for (std::size_t k = last_request + 1; k < r.plant.size(); ++k) {
    if (r.plant[k].fresh && r.plant[k].source == safe) {
      supervisor_safe = k;
      break;
    }
  }
  ASSERT_LT(supervisor_safe, r.plant.size())
      << "the supervisor never answered with its safe state after sample " << last_request;
  // The valve's first null of that stretch, by either layer.
  std::size_t first_safe = supervisor_safe;
  while (first_safe > last_request + 1 && r.plant[first_safe - 1].source == safe) --first_safe;
  std::size_t last_answered = 0;
  for (std::size_t k = 0; k < first_safe; ++k) {
    if (r.plant[k].fresh && r.plant[k].source != safe) last_answered = k;
  }
  EXPECT_GT(last_answered, 0u);
  EXPECT_LE(first_safe - last_answered, max_samples)
      << "last answered sample " << last_answered << ", first safe " << first_safe;
  for (std::size_t k = supervisor_safe; k < r.plant.size(); ++k) {
    if (r.plant[k].u_applied_ma == 0.0) continue;
    std::string around;
    for (std::size_t j = (k > 12 ? k - 12 : 0); j < std::min(k + 3, r.plant.size()); ++j) {
      around += "  k=" + std::to_string(j) + " source=" + std::to_string(r.plant[j].source) +
                " fresh=" + std::to_string(r.plant[j].fresh) +
                " u=" + std::to_string(r.plant[j].u_applied_ma) + "\n";
    }
    FAIL() << "sample " << k << ": u = " << r.plant[k].u_applied_ma
           << " mA after the supervisor's safe state from " << supervisor_safe << "\n"
           << around;
  }
}

}  // namespace ehs::services::testing_support
