#pragma once
// The run and deactivate phases the loop services (ehs-filter,
// ehs-controller, ehs-supervisor) share: between activate and deactivate the
// loop asserts liveliness, gives up when an input never delivered
// (startup_timeout_s) or the service was cut off (exit_when_cut_off_s), and
// publishes timing statistics every stats_period_s; the deactivate report
// maps how the loop ended to the lifecycle state and the exit code.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "services/app/service_shell.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

enum class LoopEnd { kStopped, kStartupTimeout, kCutOff };

struct ServiceLoopHooks {
  // True once every input delivered its first sample.
  std::function<bool()> received_any;
  // Every period, after the checks (optional).
  std::function<void(std::int64_t now_ns)> poll;
  // Every stats_period_s: publish the periodic (non-final) statistics.
  std::function<void(std::int64_t now_ns)> publish_stats;
};

// Runs until a stop signal, --duration, the start-up timeout or a cut-off.
LoopEnd run_service_loop(DdsParticipant& dds, const ServiceOptions& o, const ServiceConfig& c,
                         CutOffWatch& cut_off, std::chrono::nanoseconds period,
                         const ServiceLoopHooks& hooks);

// Deactivate's last word, after the final statistics went out: FAILED with
// why (naming `inputs` on a start-up timeout) or INACTIVE with `detail`;
// logs `final_stats` unless the service timed out. Returns the exit code.
int finish_service(const char* service, ServiceReporter& report, LoopEnd end,
                   const std::string& inputs, const ServiceConfig& c,
                   const msg::TimingStats& final_stats, const CutOffWatch& cut_off,
                   const std::string& detail);

}  // namespace ehs::services
