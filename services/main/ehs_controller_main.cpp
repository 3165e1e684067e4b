// ehs-controller: the reference generator and one control law (pid, drc,
// narc). ehs/filtered_state in, ehs/valve_request out (with telemetry).
//
//   ehs-controller --scenario FILE --controller narc [--gains stable] [--rig FILE]
//                  [--domain N] [--trace-out FILE]
//                  [--inject-nan-at-s T | --inject-u-ma-at-s T U]   (tests only)
//
// Follows the supervisor's accepted law switches (ehs/supervisor_status).
// The --inject-* flags are fault injection for the supervisor's tests: from
// plant time T every request carries NaN (or U mA) instead of the law's output.

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "services/app/rig_config.h"
#include "services/app/service_loop.h"
#include "services/app/service_shell.h"
#include "services/app/trace_files.h"
#include "services/nodes/controller_node.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServiceController;
constexpr std::chrono::milliseconds kPoll{10};

// Test-only fault injection, taken out of argv before the common parser.
struct Injection {
  double at_s = 0;
  double u_ma = 0;
};
std::optional<Injection> g_injection;  // NOLINT: set once in main

// Removes "--inject-nan-at-s T" / "--inject-u-ma-at-s T U"; false on a bad value.
bool take_injection(std::vector<char*>& args) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string a = args[i];
    const bool nan = a == "--inject-nan-at-s";
    const bool value = a == "--inject-u-ma-at-s";
    if (!nan && !value) continue;
    const std::size_t n = nan ? 1 : 2;
    if (i + n >= args.size()) return false;
    try {
      Injection inj;
      inj.at_s = std::stod(args[i + 1]);
      inj.u_ma = nan ? std::numeric_limits<double>::quiet_NaN() : std::stod(args[i + 2]);
      g_injection = inj;
    } catch (const std::exception&) {
      return false;
    }
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(i),
               args.begin() + static_cast<std::ptrdiff_t>(i + n + 1));
    return true;
  }
  return true;
}

int run_controller(const ServiceOptions& o, const ServiceConfig& c) {
  DdsParticipant dds(c.rig, c.qos_file, kName);
  raise_loop_thread_priority(c.rig, kName);  // before the readers (service_shell.h)
  ServiceReporter report(dds, kName);
  auto out = dds.publisher<msg::ValveRequest>(topics::kValveRequest, TopicKind::kLoopRequest);
  ControllerNode node(c.scenario, c.settings, control::parse_law(o.law), *out);  // CLI-checked
  // Queued as each request goes out and written by a thread of its own:
  // constant memory over any run length, no formatting in the loop.
  std::unique_ptr<QueuedControllerTrace> trace;
  if (!o.trace_out.empty()) {
    trace = std::make_unique<QueuedControllerTrace>(o.trace_out);
    node.set_trace_sink([&trace](const ControllerTraceRow& r) { trace->append(r); });
  }
  if (g_injection) {
    node.inject_request_fault(g_injection->at_s, g_injection->u_ma);
    log_line(kName, "TEST FAULT INJECTION: requests carry " + std::to_string(g_injection->u_ma) +
                        " mA from t=" + std::to_string(g_injection->at_s) + " s");
  }
  auto status = dds.subscribe<msg::SupervisorStatus>(
      topics::kSupervisorStatus, TopicKind::kState,
      [&node](const msg::SupervisorStatus& m, std::int64_t now) { node.on_status(m, now); });
  ReaderEvents ev;
  ev.on_liveliness = [&node](bool a, std::int64_t now) { node.on_filtered_liveliness(a, now); };
  ev.on_deadline_missed = [&node](std::uint64_t n, std::int64_t now) {
    node.on_filtered_deadline(n, now);
  };
  auto in = dds.subscribe<msg::FilteredState>(
      topics::kFilteredState, TopicKind::kLoop,
      [&node](const msg::FilteredState& m, std::int64_t now) { node.on_filtered(m, now); }, ev);
  CutOffWatch cut_off(c.rig.timing(), kName);
  cut_off.input(*in);
  cut_off.output(*out);
  report.state(msg::LIFECYCLE_ACTIVE, "law " + o.law);

  ServiceLoopHooks hooks;
  hooks.received_any = [&node] { return node.received_any(); };
  hooks.publish_stats = [&](std::int64_t now) { report.stats(node.stats(now, false)); };
  const LoopEnd end = run_service_loop(dds, o, c, cut_off, kPoll, hooks);
  in.reset();
  status.reset();
  const msg::TimingStats st = node.stats(wall_clock_ns(), true);
  report.stats(st);
  if (trace) trace->close();
  return finish_service(kName, report, end, "ehs/filtered_state", c, st, cut_off, "stopped");
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  if (!ehs::services::take_injection(args)) {
    ehs::services::log_line(ehs::services::kName,
                            "usage: --inject-nan-at-s T | --inject-u-ma-at-s T U (numbers)");
    return ehs::services::kExitConfig;
  }
  return ehs::services::service_main(ehs::services::topics::kServiceController,
                                     static_cast<int>(args.size()), args.data(), true, true,
                                     ehs::services::run_controller);
}
