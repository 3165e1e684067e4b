#include "services/nodes/controller_node.h"


#include "config/current_limit.h"
#include "services/nodes/relay_admission.h"
#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"

namespace ehs::services {

ControllerNode::ControllerNode(const config::Scenario& scenario, const LoopSettings& settings,
                               control::LawId law, Publisher<msg::ValveRequest>& out)
    : settings_(settings),
      out_(out),
      law_(scenario.controller(), config::law_current_limit_ma(scenario), settings.sample_time_s,
           law),
      schedule_(control::law_schedule(scenario)),
      reference_(scenario.reference()),
      monitor_(topics::kFilteredState, settings.thresholds, settings.watchdog_ns,
               topics::kServiceFilter, settings.sequence) {}

void ControllerNode::on_filtered(const msg::FilteredState& m, std::int64_t now_ns) {
  on_filtered(m, SampleOrigin{}, now_ns);
}

void ControllerNode::on_filtered_writer_gone(const WriterId& w, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.writer_gone(w);
}

void ControllerNode::on_filtered(const msg::FilteredState& m, const SampleOrigin& from,
                                 std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!monitor_.admit(from)) return;  // a foreign writer: counted, never controlled on
  if (!admit_relay_input(m, now_ns, monitor_, last_, out_)) return;
  if (monitor_.take_new_run()) {
    // A restarted plant (SampleStamp.run_id): a new run, as at t = 0, whose
    // scheduled switches come again at its own samples (the supervisor's
    // RigSupervisor::restart_plant starts its schedule over too).
    law_.start_run();
    last_u_ma_ = 0.0;
    next_scheduled_ = 0;
  }
  const control::FilteredState f = from_msg(m);
  // t_k travels in the stamp unchanged, so this is reference.at(k T) of ehs-sim.
  const control::ReferenceSample r = reference_.at(f.t);
  if (next_scheduled_ < schedule_.size() && schedule_[next_scheduled_].k <= f.seq) {
    const control::ScheduledSwitch& sw = schedule_[next_scheduled_++];
    law_.switch_to(sw.law, f, r, last_u_ma_, sw.keep_estimates);
    ++seen_switches_;
    pending_law_.reset();
  } else if (pending_law_) {
    // At this sample boundary, from this sample's state: bumpless.
    law_.switch_to(*pending_law_, f, r, last_u_ma_, pending_keep_state_);
    pending_law_.reset();
  }
  control::ControlOutput u = law_.update(f, r, settings_.sample_time_s);
  last_u_ma_ = u.u_ma;
  if (inject_at_s_ && f.t >= *inject_at_s_) u.u_ma = inject_u_ma_;
  last_ = to_msg(u, r, to_msg(law_.active()), answer_stamp(m.stamp(), now_ns));
  if (inject_seq_at_s_ && f.t >= *inject_seq_at_s_) {
    inject_seq_at_s_.reset();  // once
    msg::ValveRequest wild = *last_;
    wild.stamp().seq(inject_seq_);
    out_.publish(wild);
  } else {
    out_.publish(*last_);
  }
  if (trace_sink_) {
    trace_sink_({f.seq, f, r, u});
  } else if (keep_trace_) {
    trace_.push_back({f.seq, f, r, u});
  }
}

void ControllerNode::on_filtered_liveliness(const SampleOrigin& writer, bool alive, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.on_liveliness(writer, alive);  // counts the paired writer's losses only
}

void ControllerNode::on_filtered_deadline(std::uint64_t total, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.on_deadline_missed(total);
}

void ControllerNode::on_status(const msg::SupervisorStatus& m, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<control::LawId> law = law_from_msg(m.active_law());
  const bool first = !seen_status_;
  seen_status_ = true;
  if (first && next_scheduled_ == 0) {
    seen_switches_ = m.law_switches();
    if (m.mode() == msg::MODE_INIT || law == law_.active()) return;
  } else {
    // A count not above ours is old news, or our own scheduled switch.
    if (m.law_switches() <= seen_switches_) return;
    seen_switches_ = m.law_switches();
  }
  if (!law) return;
  pending_law_ = *law;
  pending_keep_state_ = !m.reset_estimates();
}

void ControllerNode::inject_request_fault(double t_s, double u_ma) {
  std::lock_guard<std::mutex> lock(mu_);
  inject_at_s_ = t_s;
  inject_u_ma_ = u_ma;
}

void ControllerNode::inject_seq_fault(double t_s, std::uint64_t seq) {
  std::lock_guard<std::mutex> lock(mu_);
  inject_seq_at_s_ = t_s;
  inject_seq_ = seq;
}

std::string ControllerNode::active_law() const {
  std::lock_guard<std::mutex> lock(mu_);
  return std::string(control::law_name(law_.active()));
}

bool ControllerNode::received_any() const {
  std::lock_guard<std::mutex> lock(mu_);
  return monitor_.classifier().counts().received > 0;
}

void ControllerNode::set_trace_sink(std::function<void(const ControllerTraceRow&)> sink) {
  std::lock_guard<std::mutex> lock(mu_);
  trace_sink_ = std::move(sink);
}

void ControllerNode::keep_trace(bool on) {
  std::lock_guard<std::mutex> lock(mu_);
  keep_trace_ = on;
}

std::vector<ControllerTraceRow> ControllerNode::take_trace() {
  std::lock_guard<std::mutex> lock(mu_);
  return std::move(trace_);
}

msg::TimingStats ControllerNode::stats(std::int64_t now_ns, bool final_report) const {
  std::lock_guard<std::mutex> lock(mu_);
  msg::TimingStats s = monitor_.report(topics::kServiceController, now_ns, final_report);
  s.offered_deadline_misses(out_.offered_deadline_misses());
  return s;
}

}  // namespace ehs::services
