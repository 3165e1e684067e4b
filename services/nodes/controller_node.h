#pragma once
// Loop logic of ehs-controller: the reference generator and one control law
// (controller/control_law_factory.h: pid, drc, narc) behind the topics.
// msg::FilteredState in, msg::ValveRequest out (with the law's telemetry).
// No DDS; time is an argument.
//
// r = reference.at(t_k), out = law.update(f, r, T) for every new sample, in
// order, as sim/closed_loop.h; a repeat of the newest sample is answered from
// the cache, an older one is dropped.

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/control_law.h"
#include "controller/filtered_state.h"
#include "controller/reference_generator.h"
#include "idl/ehs_config.pb.h"
#include "idl/ehs_topics.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/publisher.h"
#include "services/timing/topic_monitor.h"

namespace ehs::services {

// What the controller knows about one sample, for the run's trace.
struct ControllerTraceRow {
  std::uint64_t k = 0;
  control::FilteredState filtered;
  control::ReferenceSample reference;
  control::ControlOutput output;
};

class ControllerNode {
 public:
  // Throws std::invalid_argument for an unknown law name.
  ControllerNode(const config::Scenario& scenario, const LoopSettings& settings,
                 std::string_view law, Publisher<msg::ValveRequest>& out);

  void on_filtered(const msg::FilteredState& m, std::int64_t now_ns);
  void on_filtered_liveliness(bool alive, std::int64_t now_ns);
  void on_filtered_deadline(std::uint64_t total, std::int64_t now_ns);

  bool received_any() const;
  void keep_trace(bool on);
  std::vector<ControllerTraceRow> take_trace();
  msg::TimingStats stats(std::int64_t now_ns, bool final_report) const;

 private:
  const LoopSettings settings_;
  Publisher<msg::ValveRequest>& out_;
  std::unique_ptr<control::ControlLaw> law_;
  msg::ControlLawId law_id_;
  control::ReferenceGenerator reference_;
  mutable std::mutex mu_;
  std::optional<msg::ValveRequest> last_;
  TopicMonitor monitor_;
  bool keep_trace_ = false;
  std::vector<ControllerTraceRow> trace_;
};

}  // namespace ehs::services
