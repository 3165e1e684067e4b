// ehs-filter: the measurement chain (10 Hz pressure low-pass) in its own
// process. ehs/sensor_sample in, ehs/filtered_state out.
//
//   ehs-filter --scenario FILE [--rig FILE] [--domain N]

#include <chrono>

#include "services/app/rig_config.h"
#include "services/app/service_shell.h"
#include "services/nodes/filter_node.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServiceFilter;
constexpr std::chrono::milliseconds kPoll{10};

int run_filter(const ServiceOptions& o, const ServiceConfig& c) {
  DdsParticipant dds(c.rig, c.qos_file, kName);
  ServiceReporter report(dds, kName);
  auto out = dds.publisher<msg::FilteredState>(topics::kFilteredState, TopicKind::kLoop);
  FilterNode node(c.scenario, c.settings, *out);
  ReaderEvents ev;
  ev.on_liveliness = [&node](bool a, std::int64_t now) { node.on_sensor_liveliness(a, now); };
  ev.on_deadline_missed = [&node](std::uint64_t n, std::int64_t now) {
    node.on_sensor_deadline(n, now);
  };
  auto in = dds.subscribe<msg::SensorSample>(
      topics::kSensorSample, TopicKind::kLoop,
      [&node](const msg::SensorSample& m, std::int64_t now) { node.on_sensor(m, now); }, ev);
  CutOffWatch cut_off(c.rig.timing(), kName);
  cut_off.input(*in);
  cut_off.output(*out);
  report.state(msg::LIFECYCLE_ACTIVE, "");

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
    if (!cut_off.ok(now)) return false;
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
    const std::string what = "no ehs/sensor_sample within " +
                             seconds_text(c.rig.timing().startup_timeout_s());
    log_line(kName, what);
    report.state(msg::LIFECYCLE_FAILED, what);
    return kExitStartupTimeout;
  }
  log_line(kName, describe(st));
  if (!cut_off.what().empty()) {
    report.state(msg::LIFECYCLE_FAILED, cut_off.what());
    return kExitCutOff;
  }
  report.state(msg::LIFECYCLE_INACTIVE, "stopped");
  return kExitOk;
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  return ehs::services::service_main(ehs::services::topics::kServiceFilter, argc, argv, false,
                                     false, ehs::services::run_filter);
}
