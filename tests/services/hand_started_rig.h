#pragma once
// The rig's four services started by hand, as a deployment without ehs-rig
// starts them: one scenario, one rig file, one domain, and each service's log
// in the test's folder. For the integration tests that kill, stop, restart or
// replace one service of a running rig.

#include <signal.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "integration_helpers.h"
#include "services/launcher/child_process.h"

namespace ehs::services::testing_support {

constexpr const char* kSupervisorService = "ehs-supervisor";
constexpr const char* kControllerService = "ehs-controller";
constexpr const char* kFilterService = "ehs-filter";
constexpr const char* kPlantService = "ehs-plant";

class HandStartedRig {
 public:
  // The options every service shares. `dir` holds the logs.
  HandStartedRig(std::string dir, const std::string& scenario, const std::string& rig,
                 const std::string& domain, const std::string& gains = "stable")
      : dir_(std::move(dir)),
        common_({"--scenario", scenario, "--gains", gains, "--rig", rig, "--domain", domain}) {}
  HandStartedRig(const HandStartedRig&) = delete;
  HandStartedRig& operator=(const HandStartedRig&) = delete;
  ~HandStartedRig() { stop_all(); }

  // A service's argv: its binary, the shared options, then `extra`.
  std::vector<std::string> argv(const char* service,
                                const std::vector<std::string>& extra = {}) const {
    return service_argv(service, common_, extra);
  }

  // Starts `service`; one started before is stopped and reaped first (its
  // log stays: the new incarnation logs to <service>.<n>.log).
  ChildProcess& start(const char* service, const std::vector<std::string>& extra = {}) {
    Service& s = services_[service];
    if (s.process) s.process->stop(std::chrono::milliseconds(1000));
    const std::string log = dir_ + "/" + service +
                            (s.started == 0 ? "" : "." + std::to_string(s.started)) + ".log";
    ++s.started;
    s.logs.push_back(log);
    s.process = std::make_unique<ChildProcess>(service, argv(service, extra), log);
    return *s.process;
  }

  // The supervisor, the controller (NARC), the filter and the plant, in that
  // order, each with its own extra options.
  void start_all(const std::map<std::string, std::vector<std::string>>& extra = {}) {
    auto of = [&](const char* service) {
      const auto it = extra.find(service);
      return it == extra.end() ? std::vector<std::string>() : it->second;
    };
    start(kSupervisorService, of(kSupervisorService));
    std::vector<std::string> controller = {"--controller", "narc"};
    const std::vector<std::string> more = of(kControllerService);
    controller.insert(controller.end(), more.begin(), more.end());
    start(kControllerService, controller);
    start(kFilterService, of(kFilterService));
    start(kPlantService, of(kPlantService));
  }

  ChildProcess& process(const char* service) { return *services_.at(service).process; }

  // SIGKILLs `service` and reaps it.
  void kill(const char* service) {
    ChildProcess& p = process(service);
    ::kill(p.pid(), SIGKILL);
    p.stop(std::chrono::milliseconds(1000));
  }

  // Waits until `service` has ended (true) or timeout_s passed.
  bool wait_ended(const char* service, double timeout_s) {
    ChildProcess& p = process(service);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (p.running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return !p.running();
  }

  // The newest incarnation's log.
  std::string log(const char* service) const {
    return read_text(services_.at(service).logs.back());
  }

  // Every log of every incarnation, each headed by its file name.
  std::string logs() const {
    std::string all;
    for (const auto& [name, s] : services_) {
      for (const std::string& path : s.logs) all += path + ":\n" + read_text(path);
    }
    return all;
  }

  // SIGTERM to the plant first (the loop's driver), the supervisor last.
  void stop_all(std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
    for (const char* service :
         {kPlantService, kFilterService, kControllerService, kSupervisorService}) {
      const auto it = services_.find(service);
      if (it != services_.end() && it->second.process) it->second.process->stop(grace);
    }
  }

 private:
  struct Service {
    std::unique_ptr<ChildProcess> process;
    int started = 0;
    std::vector<std::string> logs;
  };
  std::string dir_;
  std::vector<std::string> common_;
  std::map<std::string, Service> services_;
};

}  // namespace ehs::services::testing_support
