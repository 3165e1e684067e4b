#include "services/nodes/filter_node.h"

#include "services/nodes/relay_admission.h"
#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"

namespace ehs::services {

FilterNode::FilterNode(const config::Scenario& scenario, const LoopSettings& settings,
                       Publisher<msg::FilteredState>& out)
    : out_(out),
      filter_(scenario.filter(), settings.sample_time_s),
      monitor_(topics::kSensorSample, settings.thresholds, settings.watchdog_ns,
               topics::kServicePlant, settings.sequence) {}

void FilterNode::on_sensor(const msg::SensorSample& m, std::int64_t now_ns) {
  on_sensor(m, SampleOrigin{}, now_ns);
}

void FilterNode::on_sensor_writer_gone(const WriterId& w, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.writer_gone(w);
}

void FilterNode::on_sensor(const msg::SensorSample& m, const SampleOrigin& from,
                           std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!monitor_.admit(from)) return;  // a foreign writer: counted, never filtered
  if (!admit_relay_input(m, now_ns, monitor_, last_, out_)) return;
  if (monitor_.take_new_run()) filter_.reset();  // a restarted plant: a new run, as at t = 0
  const control::FilteredState f = filter_.filter(from_msg(m));
  last_ = to_msg(f, answer_stamp(m.stamp(), now_ns));
  out_.publish(*last_);
}

void FilterNode::on_sensor_liveliness(const SampleOrigin& writer, bool alive, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.on_liveliness(writer, alive);  // counts the paired writer's losses only
}

void FilterNode::on_sensor_deadline(std::uint64_t total, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.on_deadline_missed(total);
}

bool FilterNode::received_any() const {
  std::lock_guard<std::mutex> lock(mu_);
  return monitor_.classifier().counts().received > 0;
}

msg::TimingStats FilterNode::stats(std::int64_t now_ns, bool final_report) const {
  std::lock_guard<std::mutex> lock(mu_);
  msg::TimingStats s = monitor_.report(topics::kServiceFilter, now_ns, final_report);
  s.offered_deadline_misses(out_.offered_deadline_misses());
  return s;
}

}  // namespace ehs::services
