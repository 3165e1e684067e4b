// ehs-filter: the measurement chain (10 Hz pressure low-pass) in its own
// process. ehs/sensor_sample in, ehs/filtered_state out.
//
//   ehs-filter --scenario FILE [--rig FILE] [--domain N]

#include <chrono>

#include "services/app/realtime_priority.h"
#include "services/app/rig_config.h"
#include "services/app/service_loop.h"
#include "services/app/service_main.h"
#include "services/nodes/filter_node.h"
#include "services/pubsub/node_input.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServiceFilter;
constexpr std::chrono::milliseconds kPoll{10};

int run_filter(const ServiceOptions& o, const ServiceConfig& c) {
  DdsParticipant dds(c.rig, c.qos_file, kName);
  raise_loop_thread_priority(c.rig, kName);  // before the readers (realtime_priority.h)
  ServiceReporter report(dds, kName, o.health_file);
  auto out = dds.publisher<msg::FilteredState>(topics::kFilteredState, TopicKind::kLoop);
  FilterNode node(c.scenario, c.settings, *out);
  auto in = subscribe_node_input<msg::SensorSample>(
      dds, topics::kSensorSample, TopicKind::kLoop, node,
      {&FilterNode::on_sensor, &FilterNode::on_sensor_liveliness, &FilterNode::on_sensor_deadline,
       &FilterNode::on_sensor_writer_gone});
  CutOffWatch cut_off(c.rig.timing(), kName);
  cut_off.input(*in);
  cut_off.output(*out);
  report.state(msg::LIFECYCLE_ACTIVE, "");

  ServiceLoopHooks hooks;
  hooks.received_any = [&node] { return node.received_any(); };
  hooks.publish_stats = [&](std::int64_t now) { report.stats(node.stats(now, false)); };
  const LoopEnd end = run_service_loop(dds, o, c, cut_off, kPoll, hooks);
  in.reset();
  const msg::TimingStats st = node.stats(wall_clock_ns(), true);
  report.stats(st);
  return finish_service(kName, report, end, "ehs/sensor_sample", c, st, cut_off, "stopped");
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  ehs::services::ServiceProgram p;
  p.name = ehs::services::topics::kServiceFilter;
  p.run = ehs::services::run_filter;
  return ehs::services::service_main(p, argc, argv);
}
