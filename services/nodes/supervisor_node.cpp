#include "services/nodes/supervisor_node.h"

#include <algorithm>

#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"
#include "supervisor/time_text.h"

namespace ehs::services {
namespace {

// A queued mode command waits at most this long for a sample to step it;
// then poll() steps without one (a lockstep plant that waits, a paused rig).
constexpr std::int64_t kIdleCommandWaitNs = 20'000'000;
// Faults kept in SupervisorStatus.fault_history (it holds 1024 characters).
constexpr std::size_t kFaultHistoryLength = 8;
constexpr std::size_t kFaultHistoryChars = 1023;
constexpr std::size_t kReasonChars = 255;
constexpr const char* kOwnClient = "ehs-supervisor";

msg::CommandSource to_msg_source(supervisor::CommandSource s) {
  return s == supervisor::CommandSource::kRequest || s == supervisor::CommandSource::kHeldRequest
             ? msg::COMMAND_FROM_REQUEST
             : msg::COMMAND_SAFE_STATE;
}

bool safe_source(supervisor::CommandSource s) {
  return s == supervisor::CommandSource::kSafeNull || s == supervisor::CommandSource::kPositionHold;
}

std::string clip(const std::string& s, std::size_t n) { return s.size() <= n ? s : s.substr(0, n); }

}  // namespace

SupervisorNode::SupervisorNode(const config::Scenario& scenario, const LoopSettings& settings,
                               Publisher<msg::ValveCommand>& commands,
                               Publisher<msg::SupervisorStatus>& status, SupervisorStart start,
                               Publisher<msg::ModeAck>* acks, double auto_run_join_window_s)
    : settings_(settings),
      start_(start),
      commands_(commands),
      status_(status),
      acks_(acks),
      sup_(scenario.supervisor(), scenario.controller().current_limit_ma()),
      join_window_s_(auto_run_join_window_s),
      requests_(topics::kValveRequest, settings.thresholds, settings.watchdog_ns),
      sensors_(topics::kSensorSample, settings.thresholds, settings.watchdog_ns) {
  if (const auto id = law_id(sup_.state().active_law)) request_law_ = *id;
}

void SupervisorNode::publish_command(const msg::ValveCommand& c) {
  last_command_ = c;
  commands_.publish(c);
}

const supervisor::SupervisorOutput& SupervisorNode::step(
    const msg::SensorSample& sample, const std::optional<msg::ValveRequest>& request,
    std::int64_t now_ns) {
  supervisor::SupervisorInput in;
  // The plant's time of the sample; an idle step (poll) repeats the last one.
  in.t = std::max(sample.stamp().sample_time_s(), last_t_);
  in.measurement = from_msg(sample);
  if (request) {
    in.request = supervisor::ValveRequest{request->u_ma(), request->stamp().seq(),
                                          request->stamp().sample_time_s()};
  }
  in.controller_alive = controller_alive_;
  in_flight_.reset();
  if (!queued_.empty()) {
    in_flight_ = std::move(queued_.front());
    queued_.pop_front();
    in.command = in_flight_->command;
  }
  if (request && !started_) {
    started_ = true;
    request_law_ = request->law() <= static_cast<std::uint32_t>(msg::LAW_NARC)
                       ? static_cast<msg::ControlLawId>(request->law())
                       : request_law_;
    const std::string law(law_name(request_law_));
    if (!operated_locked()) {
      // As ehs-sim: RUNNING with the controller's law. A late first sample
      // already went to STANDBY in on_sensor, so this run was seen from its start.
      sup_.auto_run(law, supervisor::RunJoin{first_sample_t_.value_or(in.t), join_window_s_});
    } else if (!in.command && law != sup_.state().active_law) {
      // Operated: the law the controller runs is the active one (not acknowledged).
      in.command = supervisor::ModeCommand{0, supervisor::CommandKind::kSwitchLaw, law};
    }
  }
  const supervisor::Mode before = sup_.mode();
  const supervisor::SupervisorOutput& out = sup_.step(in);
  last_t_ = in.t;
  last_step_wall_ns_ = now_ns;
  stepped_seq_ = std::max(stepped_seq_.value_or(0), sample.stamp().seq());
  last_source_ = out.source;
  consecutive_misses_ = out.consecutive_misses;
  bool changed = out.mode != before;
  if (out.new_fault) {
    fault_history_.push_back(supervisor::time_text(out.new_fault->t) + ": " +
                             out.new_fault->detail +
                             (out.new_fault->cause == supervisor::FaultCause::kControllerLost &&
                                      !controller_verdict_.empty()
                                  ? " (" + controller_verdict_ + ")"
                                  : std::string()));
    if (fault_history_.size() > kFaultHistoryLength) fault_history_.pop_front();
    changed = true;
  }
  if (out.ack && in_flight_) {
    handle_ack(out, now_ns);
    changed = true;
  }
  in_flight_.reset();
  if (changed) publish_status_locked(now_ns);
  return out;
}

void SupervisorNode::handle_ack(const supervisor::SupervisorOutput& out, std::int64_t now_ns) {
  const supervisor::CommandAck& ack = *out.ack;
  if (ack.accepted && ack.kind == supervisor::CommandKind::kSwitchLaw) {
    ++law_switches_;
    reset_estimates_ = in_flight_->reset_estimates;
  }
  if (acks_ == nullptr) return;
  msg::ModeAck m;
  m.request_id(ack.request_id);
  m.client(clip(in_flight_->client, 63));
  m.accepted(ack.accepted);
  m.reason(clip(ack.reason, kReasonChars));
  m.mode_after(static_cast<msg::SupervisorMode>(ack.mode_after));
  m.publish_time_ns(now_ns);
  acks_->publish(m);
}

void SupervisorNode::step_and_answer(const msg::SensorSample& sample,
                                     const std::optional<msg::ValveRequest>& request,
                                     const msg::SampleStamp& answer, bool publish_held,
                                     std::int64_t now_ns) {
  const supervisor::SupervisorOutput& out = step(sample, request, now_ns);
  const bool from_request = out.source == supervisor::CommandSource::kRequest ||
                            out.source == supervisor::CommandSource::kHeldRequest;
  if (out.source == supervisor::CommandSource::kHeldRequest && !publish_held) return;
  msg::ValveCommand c =
      make_command(out.u_ma, out.requested_u_ma, to_msg_source(out.source), answer);
  c.limited(out.limited);
  if (from_request) ++forwarded_;
  if (out.limited) ++limited_;
  publish_command(c);
}

void SupervisorNode::on_request(const msg::ValveRequest& m, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (stopped_) return;
  if (stalled_) {
    stalled_ = false;  // it answers again (the latched fault stays until reset)
    controller_alive_ = liveliness_alive_;
  }
  if (!is_finite(m)) {
    // Counted here and by the supervisor (non-finite), which treats it as missing.
    requests_.on_rejected();
  } else {
    const Arrival a = requests_.on_sample(m.stamp(), now_ns);
    if (a == Arrival::kDuplicate && last_command_ && last_command_->stamp().seq() == m.stamp().seq()) {
      last_command_->stamp(answer_stamp(m.stamp(), now_ns));  // a re-send: the cached answer
      commands_.publish(*last_command_);
      return;
    }
    Arrival verdict = a;
    if (a == Arrival::kDuplicate) {
      // Not answered yet (the first one came too late): a re-send is judged afresh.
      verdict = requests_.classifier().judge_age(now_ns - m.stamp().origin_time_ns());
    }
    if (verdict == Arrival::kStale || verdict == Arrival::kTooLate) return;  // the plant moved on
  }
  const std::uint64_t seq = m.stamp().seq();
  if (stepped_seq_ && seq <= *stepped_seq_) return;  // that sample was stepped without it
  if (!newest_sensor_ || seq > newest_sensor_->stamp().seq()) {
    waiting_request_ = m;  // its sensor sample is on the way: step it then, with its measurement
    return;
  }
  if (seq < newest_sensor_->stamp().seq()) return;  // overtaken: that sample counts as missed
  step_and_answer(*newest_sensor_, m, answer_stamp(m.stamp(), now_ns), true, now_ns);
}

void SupervisorNode::on_sensor(const msg::SensorSample& m, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!is_finite(m)) {
    sensors_.on_rejected();
    return;
  }
  const Arrival a = sensors_.on_sample(m.stamp(), now_ns);
  if (a == Arrival::kStale) return;
  if (a == Arrival::kDuplicate) {
    // A lockstep re-send that this node answered itself (safe state): the same answer.
    if ((stopped_ || !controller_alive_) && last_command_ &&
        last_command_->stamp().seq() == m.stamp().seq()) {
      last_command_->stamp().publish_time_ns(now_ns);
      commands_.publish(*last_command_);
    }
    return;
  }
  const std::optional<msg::SensorSample> previous = newest_sensor_;
  newest_sensor_ = m;
  newest_sensor_arrival_ns_ = now_ns;
  if (stopped_) {
    publish_command(make_command(0.0, 0.0, msg::COMMAND_SAFE_STATE, answer_stamp(m.stamp(), now_ns)));
    return;
  }
  if (!first_sample_t_) {
    first_sample_t_ = m.stamp().sample_time_s();
    const supervisor::RunJoin join{*first_sample_t_, join_window_s_};
    if (start_ == SupervisorStart::kAutoRun && !join.from_start()) {
      // Joined a running loop: STANDBY now (the library's row), never auto-run.
      // The law is not used by that row; the active one is always known.
      sup_.auto_run(sup_.state().active_law, join);
      joined_late_ = true;
      publish_status_locked(now_ns);
    }
  }
  const bool may_step = started_ || operated_locked();
  if (!may_step) return;  // auto-run from the start waits for the first request
  if (!settings_.lockstep && previous &&
      (!stepped_seq_ || *stepped_seq_ < previous->stamp().seq())) {
    // Real time: the previous sample got no usable request. Its step is a
    // miss; a safe or idle answer goes out for this sample.
    step_and_answer(*previous, std::nullopt, answer_stamp(m.stamp(), now_ns), false, now_ns);
  }
  if (waiting_request_ && waiting_request_->stamp().seq() == m.stamp().seq()) {
    const msg::ValveRequest r = *waiting_request_;
    waiting_request_.reset();
    step_and_answer(m, r, answer_stamp(r.stamp(), now_ns), true, now_ns);
    return;
  }
  waiting_request_.reset();
  if (!controller_alive_) {
    step_and_answer(m, std::nullopt, answer_stamp(m.stamp(), now_ns), true, now_ns);
  }
}

void SupervisorNode::on_command(const msg::ModeCommand& m, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  QueuedCommand q;
  q.client = m.client().to_string();
  q.reset_estimates = m.reset_estimates();
  q.command.request_id = m.request_id();
  const auto kind = static_cast<std::uint32_t>(m.command());
  if (kind >= static_cast<std::uint32_t>(supervisor::kCommandKindCount)) {
    if (acks_ != nullptr) {
      msg::ModeAck ack;
      ack.request_id(m.request_id());
      ack.client(clip(q.client, 63));
      ack.accepted(false);
      ack.reason("unknown command kind " + std::to_string(kind) +
                 " (expected arm, start, hold, stop, estop, reset or switch)");
      ack.mode_after(static_cast<msg::SupervisorMode>(sup_.mode()));
      ack.publish_time_ns(now_ns);
      acks_->publish(ack);
    }
    return;
  }
  q.command.kind = static_cast<supervisor::CommandKind>(kind);
  q.command.law = std::string(law_name(m.law()));
  queued_.push_back(std::move(q));
}

void SupervisorNode::controller_lost(const std::string& verdict, std::int64_t now_ns) {
  controller_alive_ = false;
  controller_verdict_ = verdict;
  const bool may_step = started_ || operated_locked();
  if (stopped_ || !may_step || !newest_sensor_) return;
  if (!stepped_seq_ || *stepped_seq_ < newest_sensor_->stamp().seq()) {
    // The pending sample is answered now, with the controller lost.
    step_and_answer(*newest_sensor_, std::nullopt,
                    answer_stamp(newest_sensor_->stamp(), now_ns), true, now_ns);
  }
}

void SupervisorNode::on_request_liveliness(bool alive, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  liveliness_alive_ = alive;
  if (alive) {
    controller_alive_ = !stalled_;
    return;
  }
  requests_.on_liveliness_lost();
  const double t = newest_sensor_ ? newest_sensor_->stamp().sample_time_s() : 0.0;
  controller_lost("controller lost: liveliness of ehs/valve_request expired at " +
                      supervisor::time_text(t),
                  now_ns);
}

void SupervisorNode::on_request_deadline(std::uint64_t total, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  requests_.on_deadline_missed(total);
}

void SupervisorNode::poll(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (stopped_) return;
  if (settings_.lockstep && controller_alive_ && started_ && newest_sensor_ && stepped_seq_ &&
      newest_sensor_->stamp().seq() > *stepped_seq_ &&
      now_ns - newest_sensor_arrival_ns_ > settings_.stall_ns) {
    stalled_ = true;
    controller_lost("controller stalled: no valve request for the pending sample at " +
                        supervisor::time_text(newest_sensor_->stamp().sample_time_s()),
                    now_ns);
  }
  const bool may_step = started_ || operated_locked();
  if (queued_.empty() || now_ns - last_step_wall_ns_ <= kIdleCommandWaitNs || !newest_sensor_ ||
      !may_step) {
    return;  // auto-run: commands wait for the first request (auto_run needs INIT)
  }
  if (!stepped_seq_ || *stepped_seq_ < newest_sensor_->stamp().seq()) {
    // The pending sample is stepped without its request, and answered.
    step_and_answer(*newest_sensor_, std::nullopt,
                    answer_stamp(newest_sensor_->stamp(), now_ns), true, now_ns);
  } else {
    step(*newest_sensor_, std::nullopt, now_ns);  // the same sample again: time stands still
  }
}

void SupervisorNode::enter_safe_state(const std::string& reason, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (stopped_) return;
  stopped_ = true;
  stop_reason_ = reason;
  if (newest_sensor_) {
    publish_command(make_command(0.0, 0.0, msg::COMMAND_SAFE_STATE,
                                 answer_stamp(newest_sensor_->stamp(), now_ns)));
  }
  publish_status_locked(now_ns);
}

void SupervisorNode::publish_status(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  publish_status_locked(now_ns);
}

bool SupervisorNode::safe_locked() const {
  const supervisor::Mode m = sup_.mode();
  return stopped_ || m == supervisor::Mode::kHold || supervisor::is_latched(m) ||
         (m == supervisor::Mode::kRunning && safe_source(last_source_));
}

std::string SupervisorNode::fault_reason_locked() const {
  const supervisor::MachineState& s = sup_.state();
  if (s.latched) {
    std::string r = s.latched->detail;
    if (s.latched->cause == supervisor::FaultCause::kControllerLost && !controller_verdict_.empty()) {
      r += " (" + controller_verdict_ + ")";
    }
    return r;
  }
  if (stopped_) return stop_reason_;
  if (s.mode == supervisor::Mode::kHold) return s.mode_reason;
  if (s.mode == supervisor::Mode::kRunning && safe_source(last_source_)) {
    return "controller stale: " + std::to_string(consecutive_misses_) +
           " consecutive valve requests missing or rejected at " + supervisor::time_text(last_t_) +
           "; safe state until a fresh request";
  }
  return "";
}

void SupervisorNode::publish_status_locked(std::int64_t now_ns) {
  const supervisor::MachineState& st = sup_.state();
  const supervisor::SupervisorCounters& n = sup_.counters();
  msg::SupervisorStatus s;
  s.publish_time_ns(now_ns);
  s.mode(static_cast<msg::SupervisorMode>(st.mode));
  s.active_law(law_id(st.active_law).value_or(request_law_));
  s.safe_state(safe_locked());
  if (newest_sensor_) {
    s.last_sample_seq(newest_sensor_->stamp().seq());
    s.last_sample_time_s(newest_sensor_->stamp().sample_time_s());
  }
  s.commands_forwarded(forwarded_);
  s.commands_limited(limited_);
  s.safe_commands(n.safe_commands);
  s.fault_reason(clip(fault_reason_locked(), kReasonChars));
  s.mode_reason(clip(stopped_ ? stop_reason_ : st.mode_reason, kReasonChars));
  s.law_switches(law_switches_);
  s.reset_estimates(reset_estimates_);
  s.consecutive_misses(consecutive_misses_);
  s.missed_requests(n.missed_requests);
  s.held_commands(n.held_commands);
  s.rejected_non_finite(n.rejected(supervisor::RequestRejection::kNonFinite));
  s.rejected_out_of_range(n.rejected(supervisor::RequestRejection::kOutOfRange));
  s.rejected_other(n.rejected_total() - s.rejected_non_finite() - s.rejected_out_of_range());
  s.stroke_limited(n.stroke_limited);
  s.pressure_limited(n.pressure_limited);
  s.commands_accepted(n.commands_accepted);
  s.commands_rejected(n.commands_rejected);
  s.faults_latched(n.faults_latched);
  std::string history;
  for (const std::string& f : fault_history_) history += f + "\n";
  if (history.size() > kFaultHistoryChars) history = history.substr(history.size() - kFaultHistoryChars);
  s.fault_history(history);
  status_.publish(s);
}

bool SupervisorNode::safe_state() const {
  std::lock_guard<std::mutex> lock(mu_);
  return safe_locked();
}

std::string SupervisorNode::fault_reason() const {
  std::lock_guard<std::mutex> lock(mu_);
  return fault_reason_locked();
}

supervisor::Mode SupervisorNode::mode() const {
  std::lock_guard<std::mutex> lock(mu_);
  return sup_.mode();
}

std::string SupervisorNode::mode_reason() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stopped_ ? stop_reason_ : sup_.state().mode_reason;
}

bool SupervisorNode::received_any() const {
  std::lock_guard<std::mutex> lock(mu_);
  return requests_.classifier().counts().received > 0 ||
         sensors_.classifier().counts().received > 0;
}

msg::TimingStats SupervisorNode::request_stats(std::int64_t now_ns, bool final_report) const {
  std::lock_guard<std::mutex> lock(mu_);
  return requests_.report(topics::kServiceSupervisor, now_ns, final_report);
}

msg::TimingStats SupervisorNode::sensor_stats(std::int64_t now_ns, bool final_report) const {
  std::lock_guard<std::mutex> lock(mu_);
  return sensors_.report(topics::kServiceSupervisor, now_ns, final_report);
}

}  // namespace ehs::services
