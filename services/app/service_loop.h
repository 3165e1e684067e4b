#pragma once
// The run and deactivate phases every rig service shares (service_main.h):
// between activate and deactivate the loop asserts liveliness, ends when the
// program says it is done, gives up when an input never delivered
// (startup_timeout_s) or the service was cut off (exit_when_cut_off_s), and
// publishes timing statistics every stats_period_s; the deactivate report
// maps how the loop ended to the lifecycle state and the exit code.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "services/app/cut_off.h"
#include "services/app/service_config.h"
#include "services/app/service_options.h"
#include "services/app/service_reporter.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

// Calls body(now_ns, tick) at start + tick * period for tick = 0, 1, 2, ...;
// after an overrun the missed ticks are skipped (tick jumps to the current
// period), never burst. Until a stop signal, the wall-clock limit (duration_s
// > 0), or body returning false. Returns true when stopped from outside.
bool run_until_stopped(std::chrono::nanoseconds period, double duration_s,
                       const std::function<bool(std::int64_t now_ns, std::uint64_t tick)>& body);

// kHandshakeStalled: under DDS-Security, during the start-up window, a rig
// process's handshake with this one never ended (handshake_watch.h).
enum class LoopEnd { kStopped, kFinished, kStartupTimeout, kCutOff, kHandshakeStalled };

struct ServiceLoopHooks {
  // True once every input delivered its first sample.
  std::function<bool()> received_any;
  // True once every input the loop needs to run has delivered (optional;
  // default received_any). Until then the service watches its DDS-Security
  // handshakes (handshake_watch.h): the supervisor hears the sensors whether
  // or not a stalled handshake keeps the controller's requests away.
  std::function<bool()> loop_inputs_ready;
  // The program's own end (the scenario is over, the recording failed); optional.
  std::function<bool()> finished;
  // Every period, after the checks (optional); tick as run_until_stopped's.
  std::function<void(std::int64_t now_ns, std::uint64_t tick)> poll;
  // Every stats_period_s: publish the periodic (non-final) statistics (optional).
  std::function<void(std::int64_t now_ns)> publish_stats;
  // When the start-up timeout started (activation); 0 = when the loop starts.
  std::int64_t activated_ns = 0;
};

// Runs until a stop signal, --duration, the program's end, the start-up
// timeout or a cut-off.
// What a service logs when a DDS-Security handshake with the rig processes
// `stalled` never finished within `timeout_s` (Fast DDS 2.9.1).
std::string handshake_stalled_text(const std::vector<std::string>& stalled, double timeout_s);

LoopEnd run_service_loop(DdsParticipant& dds, const ServiceOptions& o, const ServiceConfig& c,
                         CutOffWatch& cut_off, std::chrono::nanoseconds period,
                         const ServiceLoopHooks& hooks);

// Deactivate's last word, after the final statistics went out: FAILED with
// why (naming `inputs`, then `waiting`, on a start-up timeout), FINISHED or
// INACTIVE with `detail`; logs `final_stats` unless the service timed out.
// Returns the exit code.
int finish_service(const char* service, ServiceReporter& report, LoopEnd end,
                   const std::string& inputs, const ServiceConfig& c,
                   const msg::TimingStats& final_stats, const CutOffWatch& cut_off,
                   const std::string& detail, const std::string& waiting = "");

}  // namespace ehs::services
