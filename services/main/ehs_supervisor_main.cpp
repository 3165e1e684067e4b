// ehs-supervisor: the last writer before the valve. ehs/valve_request,
// ehs/sensor_sample, ehs/filtered_state (the loop watchdog: is the filter
// there?) and ehs/mode_command in; ehs/valve_command,
// ehs/supervisor_status and ehs/mode_ack out. The supervisor/ library behind
// the topics (services/nodes/supervisor_node.h); operated with ehsctl
// (docs/ehsctl.md) unless the rig config says supervisor_auto_run.
//
//   ehs-supervisor --scenario FILE [--rig FILE] [--domain N]

#include <chrono>

#include "services/app/log_line.h"
#include "services/app/realtime_priority.h"
#include "services/app/rig_config.h"
#include "services/app/service_loop.h"
#include "services/app/service_main.h"
#include "services/nodes/supervisor_node.h"
#include "services/pubsub/node_input.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServiceSupervisor;
// Real time: the loop watchdog and the status run at this rate (timeouts are
// config); lockstep polls every LoopSettings::lockstep_poll_ns.
constexpr std::chrono::milliseconds kRealTimePoll{1};
// The status also goes out on every change; this keeps ehsctl watch's counters fresh.
constexpr std::int64_t kStatusPeriodNs = 100'000'000;

int run_supervisor(const ServiceOptions& o, const ServiceConfig& c) {
  DdsParticipant dds(c.rig, c.qos_file, kName);
  raise_loop_thread_priority(c.rig, kName);  // before the readers (realtime_priority.h)
  ServiceReporter report(dds, kName, o.health_file);
  auto commands = dds.publisher<msg::ValveCommand>(topics::kValveCommand, TopicKind::kLoop);
  auto status = dds.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus, TopicKind::kState);
  auto acks = dds.publisher<msg::ModeAck>(topics::kModeAck, TopicKind::kState);
  SupervisorNode node(c.scenario, c.settings, *commands, *status,
                      c.rig.supervisor_auto_run() ? SupervisorStart::kAutoRun
                                                  : SupervisorStart::kOperated,
                      acks.get(), c.rig.timing().auto_run_join_window_s());
  auto sensors = subscribe_node_input<msg::SensorSample>(
      dds, topics::kSensorSample, TopicKind::kLoop, node,
      {&SupervisorNode::on_sensor, nullptr, nullptr, &SupervisorNode::on_sensor_writer_gone});
  auto filtered = subscribe_node_input<msg::FilteredState>(
      dds, topics::kFilteredState, TopicKind::kLoop, node,
      {&SupervisorNode::on_filtered, nullptr, nullptr, &SupervisorNode::on_filtered_writer_gone});
  auto requests = subscribe_node_input<msg::ValveRequest>(
      dds, topics::kValveRequest, TopicKind::kLoopRequest, node,
      {&SupervisorNode::on_request, &SupervisorNode::on_request_liveliness,
       &SupervisorNode::on_request_deadline, &SupervisorNode::on_request_writer_gone});
  auto mode_commands = subscribe_node_input<msg::ModeCommand>(
      dds, topics::kModeCommand, TopicKind::kCommand, node, {&SupervisorNode::on_command});
  CutOffWatch cut_off(c.rig.timing(), kName);
  cut_off.input(*sensors);
  cut_off.input(*requests);
  cut_off.output(*commands);
  node.publish_status(wall_clock_ns());
  report.state(msg::LIFECYCLE_ACTIVE, "");

  std::int64_t next_status = wall_clock_ns() + kStatusPeriodNs;
  bool was_safe = false;
  supervisor::Mode logged_mode = supervisor::Mode::kInit;
  ServiceLoopHooks hooks;
  hooks.received_any = [&node] { return node.received_any(); };
  hooks.loop_inputs_ready = [&node] { return node.received_loop_inputs(); };
  hooks.poll = [&](std::int64_t now, std::uint64_t) {
    node.poll(now);
    const bool safe = node.safe_state();
    const supervisor::Mode mode = node.mode();
    if (safe && (!was_safe || mode != logged_mode)) {
      log_line(kName, "safe state: " + node.fault_reason() + " [" +
                          std::string(supervisor::to_string(mode)) + "]");
    } else if (!safe && mode != logged_mode) {
      // Not a safe state: say what the operator may have to do (e.g. a
      // supervisor that joined a running loop waits in STANDBY for arm, start).
      log_line(kName, "mode " + std::string(supervisor::to_string(mode)) + ": " +
                          node.mode_reason());
    }
    was_safe = safe;
    logged_mode = mode;
    if (now >= next_status) {
      node.publish_status(now);
      next_status = now + kStatusPeriodNs;
    }
  };
  hooks.publish_stats = [&](std::int64_t now) {
    node.publish_status(now);
    report.stats(node.request_stats(now, false));
    report.stats(node.sensor_stats(now, false));
  };
  const auto period = c.settings.lockstep ? std::chrono::nanoseconds(c.settings.lockstep_poll_ns)
                                          : std::chrono::nanoseconds(kRealTimePoll);
  const LoopEnd end = run_service_loop(dds, o, c, cut_off, period, hooks);
  // deactivate: valve to its safe state before leaving.
  node.enter_safe_state("supervisor stopped", wall_clock_ns());
  mode_commands.reset();
  requests.reset();
  filtered.reset();
  sensors.reset();
  const std::int64_t now = wall_clock_ns();
  const msg::TimingStats rs = node.request_stats(now, true);
  report.stats(rs);
  const msg::TimingStats ss = node.sensor_stats(now, true);
  report.stats(ss);
  if (ss.foreign() > 0 || ss.out_of_sequence() > 0) log_line(kName, describe(ss));  // the request stats are logged below
  return finish_service(kName, report, end, "ehs/sensor_sample or ehs/valve_request", c, rs,
                        cut_off, node.fault_reason());
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  ehs::services::ServiceProgram p;
  p.name = ehs::services::topics::kServiceSupervisor;
  p.run = ehs::services::run_supervisor;
  return ehs::services::service_main(p, argc, argv);
}
