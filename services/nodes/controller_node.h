#pragma once
// Loop logic of ehs-controller: the reference generator and one control law
// (controller/control_law_factory.h: pid, drc, narc) behind the topics.
// msg::FilteredState in, msg::ValveRequest out (with the law's telemetry).
// No DDS; time is an argument.
//
// r = reference.at(t_k), out = law.update(f, r, T) for every new sample, in
// order, as sim/closed_loop.h; a repeat of the newest sample is answered from
// the cache, an older one is dropped. A sample of a new plant run (a
// restarted plant: SampleStamp.run_id, run_epoch.h) restarts every law
// (ControlLawSwitcher::start_run) before it is controlled on.
//
// Law switching: the supervisor acknowledges a `switch` and counts it in
// SupervisorStatus.law_switches; on a status whose count grew, the next
// sample switches (control::ControlLawSwitcher::switch_to, bumpless: the
// incoming law takes over from that sample's state, reference and the last
// requested current). The first status seen only sets the count, unless it
// names a law other than ours outside INIT (a controller that joins late).
// A scenario's scheduled switch (controller/law_schedule.h) is made here at
// its sample k, as ehs-sim makes it, because the supervisor's status of it
// comes after request k; it counts as one switch seen, so that status does
// not switch a second time.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/control_law.h"
#include "controller/control_law_switcher.h"
#include "controller/filtered_state.h"
#include "controller/law_schedule.h"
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
  ControllerNode(const config::Scenario& scenario, const LoopSettings& settings,
                 control::LawId law, Publisher<msg::ValveRequest>& out);

  void on_filtered(const msg::FilteredState& m, std::int64_t now_ns);
  // From a DDS reader: only the paired writer's samples are applied.
  void on_filtered(const msg::FilteredState& m, const SampleOrigin& from, std::int64_t now_ns);
  void on_filtered_writer_gone(const WriterId& w, std::int64_t now_ns);
  void on_filtered_liveliness(const SampleOrigin& writer, bool alive, std::int64_t now_ns);
  void on_filtered_deadline(std::uint64_t total, std::int64_t now_ns);
  void on_status(const msg::SupervisorStatus& m, std::int64_t now_ns);
  // Test-only fault injection (ehs-controller --inject-nan-at-s,
  // --inject-u-ma-at-s): from plant time t_s on, every request carries u_ma
  // (NaN or a value out of range), so the supervisor's rejection is testable.
  void inject_request_fault(double t_s, double u_ma);
  // Test-only (ehs-controller --inject-seq-at-s T SEQ): the first request at
  // or after plant time t_s goes out once stamped with seq instead of its
  // sample's (a producer's wild sequence number, issue 11, finding 2); a
  // repeat of that sample is answered with the true stamp.
  void inject_seq_fault(double t_s, std::uint64_t seq);
  std::string active_law() const;

  bool received_any() const;
  // Rows in memory (keep_trace: tests) or handed to a sink as each request
  // goes out (ehs-controller streams them to its trace file).
  void keep_trace(bool on);
  std::vector<ControllerTraceRow> take_trace();
  void set_trace_sink(std::function<void(const ControllerTraceRow&)> sink);
  msg::TimingStats stats(std::int64_t now_ns, bool final_report) const;

 private:
  const LoopSettings settings_;
  Publisher<msg::ValveRequest>& out_;
  control::ControlLawSwitcher law_;
  const std::vector<control::ScheduledSwitch> schedule_;
  std::size_t next_scheduled_ = 0;
  bool seen_status_ = false;
  std::uint32_t seen_switches_ = 0;  // switches made: followed, or scheduled here
  std::optional<control::LawId> pending_law_;
  bool pending_keep_state_ = true;
  double last_u_ma_ = 0.0;
  std::optional<double> inject_at_s_;
  double inject_u_ma_ = 0.0;
  std::optional<double> inject_seq_at_s_;
  std::uint64_t inject_seq_ = 0;
  control::ReferenceGenerator reference_;
  mutable std::mutex mu_;
  std::optional<msg::ValveRequest> last_;
  TopicMonitor monitor_;
  bool keep_trace_ = false;
  std::vector<ControllerTraceRow> trace_;
  std::function<void(const ControllerTraceRow&)> trace_sink_;
};

}  // namespace ehs::services
