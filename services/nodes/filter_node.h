#pragma once
// Loop logic of ehs-filter: the measurement chain between the plant's sensors
// and the controller (the 10 Hz pressure low-pass, controller/sensor_filter.h)
// in its own process, as the paper's measurement chain has it.
// msg::SensorSample in, msg::FilteredState out. No DDS; time is an argument.
//
// Every new sample is filtered once, in order, even when late (the filter's
// state must see every sample); a repeat of the newest sample is answered from
// the cache (lockstep re-send), an older one is dropped. A sample of a new
// plant run (a restarted plant: SampleStamp.run_id, run_epoch.h) restarts the
// filter from its initial state, as ehs-sim's at t = 0.

#include <cstdint>
#include <mutex>
#include <optional>

#include "controller/sensor_filter.h"
#include "idl/ehs_config.pb.h"
#include "idl/ehs_topics.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/publisher.h"
#include "services/timing/topic_monitor.h"

namespace ehs::services {

class FilterNode {
 public:
  FilterNode(const config::Scenario& scenario, const LoopSettings& settings,
             Publisher<msg::FilteredState>& out);

  void on_sensor(const msg::SensorSample& m, std::int64_t now_ns);
  // From a DDS reader: only the paired writer's samples are applied
  // (services/timing/writer_pairing.h); the others are counted as foreign.
  void on_sensor(const msg::SensorSample& m, const SampleOrigin& from, std::int64_t now_ns);
  void on_sensor_writer_gone(const WriterId& w, std::int64_t now_ns);
  void on_sensor_liveliness(const SampleOrigin& writer, bool alive, std::int64_t now_ns);
  void on_sensor_deadline(std::uint64_t total, std::int64_t now_ns);

  bool received_any() const;
  msg::TimingStats stats(std::int64_t now_ns, bool final_report) const;

 private:
  Publisher<msg::FilteredState>& out_;
  control::SensorFilter filter_;
  mutable std::mutex mu_;
  std::optional<msg::FilteredState> last_;
  TopicMonitor monitor_;
};

}  // namespace ehs::services
