#include "services/nodes/supervisor_node.h"

#include "controller/law_schedule.h"
#include "services/topics/command_source.h"
#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

// SupervisorStatus.fault_history holds 1024 characters, the reasons 256, a client 64.
constexpr std::size_t kFaultHistoryChars = 1023;
constexpr std::size_t kReasonChars = 255;
constexpr std::size_t kClientChars = 63;
constexpr std::size_t kForeignChars = 127;

std::string clip(const std::string& s, std::size_t n) { return s.size() <= n ? s : s.substr(0, n); }

supervisor::LoopStamp from_msg(const msg::SampleStamp& s) {
  return {s.seq(), s.sample_time_s(), s.origin_time_ns(), s.run_id()};
}

msg::SampleStamp to_msg(const supervisor::LoopStamp& s, std::int64_t publish_ns) {
  msg::SampleStamp m;
  m.seq(s.seq);
  m.sample_time_s(s.sample_time_s);
  m.origin_time_ns(s.origin_time_ns);
  m.publish_time_ns(publish_ns);
  m.run_id(s.run_id);
  return m;
}

// The controller's law when its first request names none the IDL knows.
std::string default_law(const config::Scenario& scenario) {
  const std::string& initial = scenario.supervisor().initial_law();
  return law_id(initial) ? initial : std::string(law_name(msg::LAW_NARC));
}

}  // namespace

SupervisorNode::SupervisorNode(const config::Scenario& scenario, const LoopSettings& settings,
                               Publisher<msg::ValveCommand>& commands,
                               Publisher<msg::SupervisorStatus>& status, SupervisorStart start,
                               Publisher<msg::ModeAck>* acks, double auto_run_join_window_s)
    : commands_(commands),
      status_(status),
      acks_(acks),
      rig_(scenario.supervisor(), scenario.supervisor().current_limit_ma(),
           supervisor::RigTimingSettings{settings.lockstep, settings.stall_ns,
                                         auto_run_join_window_s, settings.period_ns,
                                         settings.steps, settings.late_answer_periods,
                                         settings.resend_ns},
           start, default_law(scenario), *this),
      requests_(topics::kValveRequest, settings.thresholds, settings.watchdog_ns,
                topics::kServiceController, settings.sequence),
      sensors_(topics::kSensorSample, settings.thresholds, settings.watchdog_ns,
               topics::kServicePlant, settings.sequence),
      filtered_(topics::kFilteredState, settings.thresholds, settings.watchdog_ns,
                topics::kServiceFilter, settings.sequence) {
  std::vector<supervisor::RigScheduledSwitch> schedule;
  for (const control::ScheduledSwitch& sw : control::law_schedule(scenario)) {
    schedule.push_back({sw.k, std::string(control::law_name(sw.law)), sw.keep_estimates});
  }
  rig_.schedule_switches(std::move(schedule));
}

void SupervisorNode::command(const supervisor::RigValveCommand& c, std::int64_t now_ns) {
  msg::ValveCommand m =
      make_command(c.u_ma, c.requested_u_ma, to_msg(c.source), to_msg(c.stamp, now_ns));
  m.limited(c.limited);
  commands_.publish(m);
}

void SupervisorNode::ack(const supervisor::RigAck& a, std::int64_t now_ns) {
  if (acks_ == nullptr) return;
  msg::ModeAck m;
  m.request_id(a.request_id);
  m.client(clip(a.client, kClientChars));
  m.accepted(a.accepted);
  m.reason(clip(a.reason, kReasonChars));
  m.mode_after(static_cast<msg::SupervisorMode>(a.mode_after));
  m.publish_time_ns(now_ns);
  acks_->publish(m);
}

void SupervisorNode::status_changed(std::int64_t now_ns) {
  const supervisor::RigStatus st = rig_.status();
  const supervisor::SupervisorCounters& n = st.counters;
  msg::SupervisorStatus s;
  s.publish_time_ns(now_ns);
  s.mode(static_cast<msg::SupervisorMode>(st.mode));
  s.active_law(law_id(st.active_law).value_or(law_id(st.request_law).value_or(msg::LAW_NARC)));
  s.safe_state(st.safe_state);
  if (st.newest_sample) {
    s.last_sample_seq(st.newest_sample->seq);
    s.last_sample_time_s(st.newest_sample->sample_time_s);
  }
  s.commands_forwarded(st.commands_forwarded);
  s.commands_limited(st.commands_limited);
  s.safe_commands(n.safe_commands);
  s.fault_reason(clip(st.fault_reason, kReasonChars));
  s.mode_reason(clip(st.mode_reason, kReasonChars));
  s.law_switches(st.law_switches);
  s.reset_estimates(st.reset_estimates);
  s.consecutive_misses(st.consecutive_misses);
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
  const TopicMonitor* inputs[] = {&requests_, &sensors_, &filtered_};
  for (const TopicMonitor* in : inputs) {
    s.out_of_sequence(s.out_of_sequence() + in->sequence().rejected() +
                      in->run().other_run_samples());
    s.foreign_samples(s.foreign_samples() + in->pairing().foreign_samples());
  }
  for (const TopicMonitor* in : inputs) {
    if (!in->pairing().foreign_writer().empty()) {
      s.foreign_writer(clip(in->pairing().foreign_writer(), kForeignChars));
      break;
    }
  }
  const std::string& history = st.fault_history;
  s.fault_history(history.size() > kFaultHistoryChars
                      ? history.substr(history.size() - kFaultHistoryChars)
                      : history);
  status_.publish(s);
}

void SupervisorNode::on_request(const msg::ValveRequest& m, std::int64_t now_ns) {
  on_request(m, SampleOrigin{}, now_ns);
}

void SupervisorNode::on_sensor(const msg::SensorSample& m, std::int64_t now_ns) {
  on_sensor(m, SampleOrigin{}, now_ns);
}

void SupervisorNode::on_filtered(const msg::FilteredState& m, std::int64_t now_ns) {
  on_filtered(m, SampleOrigin{}, now_ns);
}

void SupervisorNode::on_request_writer_gone(const WriterId& w, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  requests_.writer_gone(w);
  // A successor alive before its predecessor left (a restarted controller).
  if (requests_.pairing().producer_alive()) rig_.on_liveliness(true, now_ns);
}

void SupervisorNode::on_sensor_writer_gone(const WriterId& w, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  sensors_.writer_gone(w);
}

void SupervisorNode::on_filtered_writer_gone(const WriterId& w, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  filtered_.writer_gone(w);
}

void SupervisorNode::on_request(const msg::ValveRequest& m, const SampleOrigin& from,
                                std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!requests_.admit(from)) return;  // a foreign writer: counted, never stepped
  if (rig_.phase() == supervisor::RigPhase::kStopped) return;  // nothing is answered any more
  supervisor::RequestArrival r;
  r.stamp = from_msg(m.stamp());
  r.u_ma = m.u_ma();
  if (m.law() <= static_cast<std::uint32_t>(msg::LAW_NARC)) {
    r.law = std::string(law_name(static_cast<msg::ControlLawId>(m.law())));
  }
  r.finite = is_finite(m);
  if (!r.finite) {
    requests_.on_rejected();  // and counted by the supervisor (non-finite), which treats it as missing
  } else {
    const Arrival a = requests_.on_sample(m.stamp(), now_ns);
    if (a == Arrival::kOutOfSequence) return;  // counted; as if it never came (a miss)
    r.repeat = a == Arrival::kDuplicate;
    // A repeat not answered yet (the first one came too late) is judged afresh.
    const Arrival verdict =
        r.repeat ? requests_.classifier().judge_age(now_ns - m.stamp().origin_time_ns()) : a;
    r.too_late = verdict == Arrival::kStale || verdict == Arrival::kTooLate;
  }
  rig_.on_request(r, now_ns);
}

void SupervisorNode::on_sensor(const msg::SensorSample& m, const SampleOrigin& from,
                               std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!sensors_.admit(from)) return;  // a foreign writer: counted, never a measurement
  if (!is_finite(m)) {
    sensors_.on_rejected();
    return;
  }
  const Arrival a = sensors_.on_sample(m.stamp(), now_ns);
  if (a == Arrival::kStale || a == Arrival::kOutOfSequence) return;
  if (sensors_.take_new_run()) rig_.restart_plant();  // a restarted plant: its seq from 0
  rig_.on_sensor(supervisor::SensorArrival{from_msg(m.stamp()), services::from_msg(m),
                                           a == Arrival::kDuplicate},
                 now_ns);
}

void SupervisorNode::on_filtered(const msg::FilteredState& m, const SampleOrigin& from,
                                 std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!filtered_.admit(from)) return;  // only the filter's output keeps the filter alive
  // A wild seq would say "the filter answered" every later sample.
  if (filtered_.on_sample(m.stamp(), now_ns) == Arrival::kOutOfSequence) return;
  rig_.on_filtered(m.stamp().seq(), now_ns);
}

void SupervisorNode::on_command(const msg::ModeCommand& m, std::int64_t now_ns) {
  on_command(m, SampleOrigin{}, now_ns);
}

void SupervisorNode::on_command(const msg::ModeCommand& m, const SampleOrigin& from,
                                std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  rig_.on_command(supervisor::RigCommand{m.request_id(), static_cast<std::uint32_t>(m.command()),
                                         std::string(law_name(m.law())), m.client().to_string(),
                                         m.reset_estimates(), origin_text(from)},
                  now_ns);
}

void SupervisorNode::on_request_liveliness(const SampleOrigin& writer, bool alive, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<bool> controller = requests_.on_liveliness(writer, alive);
  if (controller) rig_.on_liveliness(*controller, now_ns);  // a stranger's says nothing
}

void SupervisorNode::on_request_deadline(std::uint64_t total, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  requests_.on_deadline_missed(total);
}

void SupervisorNode::poll(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  rig_.poll(now_ns);
}

void SupervisorNode::enter_safe_state(const std::string& reason, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  rig_.stop(reason, now_ns);
}

void SupervisorNode::publish_status(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  status_changed(now_ns);
}

bool SupervisorNode::safe_state() const {
  std::lock_guard<std::mutex> lock(mu_);
  return rig_.safe_state();
}

std::string SupervisorNode::fault_reason() const {
  std::lock_guard<std::mutex> lock(mu_);
  return rig_.fault_reason();
}

supervisor::Mode SupervisorNode::mode() const {
  std::lock_guard<std::mutex> lock(mu_);
  return rig_.mode();
}

std::string SupervisorNode::mode_reason() const {
  std::lock_guard<std::mutex> lock(mu_);
  return rig_.mode_reason();
}

bool SupervisorNode::received_any() const {
  std::lock_guard<std::mutex> lock(mu_);
  return requests_.classifier().counts().received > 0 ||
         sensors_.classifier().counts().received > 0;
}

bool SupervisorNode::received_loop_inputs() const {
  std::lock_guard<std::mutex> lock(mu_);
  return requests_.classifier().counts().received > 0 &&
         sensors_.classifier().counts().received > 0;
}

msg::TimingStats SupervisorNode::request_stats(std::int64_t now_ns, bool final_report) const {
  std::lock_guard<std::mutex> lock(mu_);
  msg::TimingStats s = requests_.report(topics::kServiceSupervisor, now_ns, final_report);
  s.offered_deadline_misses(commands_.offered_deadline_misses());
  return s;
}

msg::TimingStats SupervisorNode::sensor_stats(std::int64_t now_ns, bool final_report) const {
  std::lock_guard<std::mutex> lock(mu_);
  return sensors_.report(topics::kServiceSupervisor, now_ns, final_report);
}

}  // namespace ehs::services
