// ehs-controller: the reference generator and one control law (pid, drc,
// narc). ehs/filtered_state in, ehs/valve_request out (with telemetry).
//
//   ehs-controller --scenario FILE --controller narc [--gains stable] [--rig FILE]
//                  [--domain N] [--trace-out FILE]

#include <chrono>

#include "services/app/rig_config.h"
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

int run_controller(const ServiceOptions& o, const ServiceConfig& c) {
  DdsParticipant dds(c.rig, c.qos_file, kName);
  ServiceReporter report(dds, kName);
  auto out = dds.publisher<msg::ValveRequest>(topics::kValveRequest, TopicKind::kLoopRequest);
  ControllerNode node(c.scenario, c.settings, o.law, *out);
  node.keep_trace(!o.trace_out.empty());
  ReaderEvents ev;
  ev.on_liveliness = [&node](bool a, std::int64_t now) { node.on_filtered_liveliness(a, now); };
  ev.on_deadline_missed = [&node](std::uint64_t n, std::int64_t now) {
    node.on_filtered_deadline(n, now);
  };
  auto in = dds.subscribe<msg::FilteredState>(
      topics::kFilteredState, TopicKind::kLoop,
      [&node](const msg::FilteredState& m, std::int64_t now) { node.on_filtered(m, now); }, ev);
  report.state(msg::LIFECYCLE_ACTIVE, "law " + o.law);

  const std::int64_t t_activate = wall_clock_ns();
  const std::int64_t stats_ns = to_ns(c.rig.timing().stats_period_s());
  std::int64_t next_stats = t_activate + stats_ns;
  bool timed_out = false;
  run_until_stopped(kPoll, o.duration_s, [&](std::int64_t now) {
    dds.assert_liveliness();  // this loop is alive (MANUAL_BY_PARTICIPANT writers)
    if (!node.received_any() && now - t_activate > c.settings.startup_ns) {
      timed_out = true;
      return false;
    }
    if (now >= next_stats) {
      report.stats(node.stats(now, false));
      next_stats = now + stats_ns;
    }
    return true;
  });
  in.reset();
  const msg::TimingStats st = node.stats(wall_clock_ns(), true);
  report.stats(st);
  if (timed_out) {
    const std::string what = "no ehs/filtered_state within " +
                             seconds_text(c.rig.timing().startup_timeout_s());
    log_line(kName, what);
    report.state(msg::LIFECYCLE_FAILED, what);
    return kExitStartupTimeout;
  }
  log_line(kName, describe(st));
  if (!o.trace_out.empty()) write_controller_trace(o.trace_out, node.take_trace());
  report.state(msg::LIFECYCLE_INACTIVE, "stopped");
  return kExitOk;
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  return ehs::services::service_main(ehs::services::topics::kServiceController, argc, argv, true,
                                     true, ehs::services::run_controller);
}
