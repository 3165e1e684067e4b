// ehs-controller: the reference generator and one control law (pid, drc,
// narc). ehs/filtered_state in, ehs/valve_request out (with telemetry).
//
//   ehs-controller --scenario FILE --controller narc [--gains stable] [--rig FILE]
//                  [--domain N] [--trace-out FILE]
//                  [--inject-nan-at-s T | --inject-u-ma-at-s T U]   (tests only)
//                  [--inject-seq-at-s T SEQ]                          (tests only)
//
// Follows the supervisor's accepted law switches (ehs/supervisor_status).
// The --inject-* flags are fault injection for the supervisor's tests: from
// plant time T every request carries NaN (or U mA) instead of the law's output;
// --inject-seq-at-s: the first request from plant time T carries seq SEQ once.

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "services/app/log_line.h"
#include "services/app/realtime_priority.h"
#include "services/app/rig_config.h"
#include "services/app/service_loop.h"
#include "services/app/service_main.h"
#include "services/app/trace_files.h"
#include "services/nodes/controller_node.h"
#include "services/pubsub/node_input.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServiceController;
constexpr std::chrono::milliseconds kPoll{10};

// Test-only fault injection (--inject-nan-at-s T, --inject-u-ma-at-s T U).
struct Injection {
  double at_s = 0;
  double u_ma = 0;
};
struct SeqInjection {
  double at_s = 0;
  std::uint64_t seq = 0;
};

int run_controller(const ServiceOptions& o, const ServiceConfig& c,
                   const std::optional<Injection>& injection,
                   const std::optional<SeqInjection>& seq_injection) {
  DdsParticipant dds(c.rig, c.qos_file, kName);
  raise_loop_thread_priority(c.rig, kName);  // before the readers (realtime_priority.h)
  ServiceReporter report(dds, kName, o.health_file);
  auto out = dds.publisher<msg::ValveRequest>(topics::kValveRequest, TopicKind::kLoopRequest);
  ControllerNode node(c.scenario, c.settings, control::parse_law(o.law), *out);  // CLI-checked
  // Queued as each request goes out and written by a thread of its own:
  // constant memory over any run length, no formatting in the loop.
  std::unique_ptr<QueuedControllerTrace> trace;
  if (!o.trace_out.empty()) {
    trace = std::make_unique<QueuedControllerTrace>(o.trace_out);
    node.set_trace_sink([&trace](const ControllerTraceRow& r) { trace->append(r); });
  }
  if (injection) {
    node.inject_request_fault(injection->at_s, injection->u_ma);
    log_line(kName, "TEST FAULT INJECTION: requests carry " + std::to_string(injection->u_ma) +
                        " mA from t=" + std::to_string(injection->at_s) + " s");
  }
  if (seq_injection) {
    node.inject_seq_fault(seq_injection->at_s, seq_injection->seq);
    log_line(kName, "TEST FAULT INJECTION: one request carries seq " +
                        std::to_string(seq_injection->seq) + " at t=" +
                        std::to_string(seq_injection->at_s) + " s");
  }
  auto status = dds.subscribe<msg::SupervisorStatus>(
      topics::kSupervisorStatus, TopicKind::kState,
      [&node](const msg::SupervisorStatus& m, std::int64_t now) { node.on_status(m, now); });
  auto in = subscribe_node_input<msg::FilteredState>(
      dds, topics::kFilteredState, TopicKind::kLoop, node,
      {&ControllerNode::on_filtered, &ControllerNode::on_filtered_liveliness,
       &ControllerNode::on_filtered_deadline, &ControllerNode::on_filtered_writer_gone});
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
  namespace svc = ehs::services;
  double nan_at_s = 0;
  std::vector<double> u_at;  // T, U
  std::pair<double, std::uint64_t> seq_at{0, 0};  // T, SEQ
  CLI::Option* seq = nullptr;
  CLI::Option* nan = nullptr;
  svc::ServiceProgram p;
  p.name = svc::topics::kServiceController;
  p.options.trace = true;
  p.options.law = true;
  p.add_options = [&](CLI::App& app) {
    nan = app.add_option("--inject-nan-at-s", nan_at_s,
                               "Tests only: from plant time T every request carries NaN");
    auto* value = app.add_option("--inject-u-ma-at-s", u_at,
                                 "Tests only: from plant time T every request carries U mA")
                      ->expected(2);
    nan->excludes(value);
    seq = app.add_option("--inject-seq-at-s", seq_at,
                         "Tests only: the first request from plant time T carries seq SEQ once");
  };
  p.run = [&](const svc::ServiceOptions& o, const svc::ServiceConfig& c) {
    std::optional<svc::Injection> injection;
    if (nan->count() > 0) injection = svc::Injection{nan_at_s, std::numeric_limits<double>::quiet_NaN()};
    if (u_at.size() == 2) injection = svc::Injection{u_at[0], u_at[1]};
    std::optional<svc::SeqInjection> seq_injection;
    if (seq->count() > 0) seq_injection = svc::SeqInjection{seq_at.first, seq_at.second};
    return svc::run_controller(o, c, injection, seq_injection);
  };
  return svc::service_main(p, argc, argv);
}
