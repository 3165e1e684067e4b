// ehs-supervisor: the last writer before the valve. ehs/valve_request and
// ehs/sensor_sample in; ehs/valve_command and ehs/supervisor_status out.
// Saturation and the safe state on lost requests (services/nodes/supervisor_node.h).
//
//   ehs-supervisor --scenario FILE [--rig FILE] [--domain N]

#include <chrono>

#include "services/app/rig_config.h"
#include "services/app/service_shell.h"
#include "services/nodes/supervisor_node.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServiceSupervisor;
// The lockstep stall watchdog and the status run at this rate (timeouts are config).
constexpr std::chrono::milliseconds kPoll{1};

int run_supervisor(const ServiceOptions& o, const ServiceConfig& c) {
  DdsParticipant dds(c.rig, c.qos_file, kName);
  ServiceReporter report(dds, kName);
  auto commands = dds.publisher<msg::ValveCommand>(topics::kValveCommand, TopicKind::kLoop);
  auto status = dds.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus, TopicKind::kState);
  SupervisorNode node(c.scenario, c.settings, *commands, *status);
  ReaderEvents req_ev;
  req_ev.on_liveliness = [&node](bool a, std::int64_t now) { node.on_request_liveliness(a, now); };
  req_ev.on_deadline_missed = [&node](std::uint64_t n, std::int64_t now) {
    node.on_request_deadline(n, now);
  };
  auto sensors = dds.subscribe<msg::SensorSample>(
      topics::kSensorSample, TopicKind::kLoop,
      [&node](const msg::SensorSample& m, std::int64_t now) { node.on_sensor(m, now); });
  auto requests = dds.subscribe<msg::ValveRequest>(
      topics::kValveRequest, TopicKind::kLoopRequest,
      [&node](const msg::ValveRequest& m, std::int64_t now) { node.on_request(m, now); }, req_ev);
  node.publish_status(wall_clock_ns());
  report.state(msg::LIFECYCLE_ACTIVE, "");

  const std::int64_t t_activate = wall_clock_ns();
  const std::int64_t stats_ns = to_ns(c.rig.timing().stats_period_s());
  std::int64_t next_stats = t_activate + stats_ns;
  bool timed_out = false;
  bool reported_safe = false;
  run_until_stopped(kPoll, o.duration_s, [&](std::int64_t now) {
    dds.assert_liveliness();  // this loop is alive (MANUAL_BY_PARTICIPANT writers)
    if (!node.received_any() && now - t_activate > c.settings.startup_ns) {
      timed_out = true;
      return false;
    }
    node.poll(now);
    if (node.safe_state() && !reported_safe) {
      reported_safe = true;
      log_line(kName, "safe state: " + node.fault_reason());
    }
    if (now >= next_stats) {
      node.publish_status(now);
      report.stats(node.request_stats(now, false));
      report.stats(node.sensor_stats(now, false));
      next_stats = now + stats_ns;
    }
    return true;
  });
  // deactivate: valve to its safe state before leaving.
  node.enter_safe_state("supervisor stopped", wall_clock_ns());
  requests.reset();
  sensors.reset();
  const std::int64_t now = wall_clock_ns();
  const msg::TimingStats rs = node.request_stats(now, true);
  report.stats(rs);
  report.stats(node.sensor_stats(now, true));
  if (timed_out) {
    const std::string what = "no ehs/sensor_sample or ehs/valve_request within " +
                             seconds_text(c.rig.timing().startup_timeout_s());
    log_line(kName, what);
    report.state(msg::LIFECYCLE_FAILED, what);
    return kExitStartupTimeout;
  }
  log_line(kName, describe(rs));
  report.state(msg::LIFECYCLE_INACTIVE, node.fault_reason());
  return kExitOk;
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  return ehs::services::service_main(ehs::services::topics::kServiceSupervisor, argc, argv, false,
                                     false, ehs::services::run_supervisor);
}
