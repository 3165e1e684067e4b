#include "services/nodes/supervisor_node.h"

#include <algorithm>
#include <cstdio>

#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

std::string at_time(const std::string& what, double t_s) {
  char t[32];
  std::snprintf(t, sizeof t, "%.3f", t_s);
  return what + " at t=" + t + " s";
}

}  // namespace

SupervisorNode::SupervisorNode(const config::Scenario& scenario, const LoopSettings& settings,
                               Publisher<msg::ValveCommand>& commands,
                               Publisher<msg::SupervisorStatus>& status)
    : settings_(settings),
      limit_ma_(scenario.controller().current_limit_ma()),
      commands_(commands),
      status_(status),
      requests_(topics::kValveRequest, settings.thresholds, settings.watchdog_ns),
      sensors_(topics::kSensorSample, settings.thresholds, settings.watchdog_ns) {}

void SupervisorNode::publish_command(const msg::ValveCommand& c) {
  last_command_ = c;
  commands_.publish(c);
}

void SupervisorNode::on_request(const msg::ValveRequest& m, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!is_finite(m)) {
    requests_.on_rejected();  // treated as missing
    return;
  }
  const Arrival a = requests_.on_sample(m.stamp(), now_ns);
  if (state_ == State::kSafe) return;  // latched until the mode machine (issue 4) resets it
  Arrival verdict = a;
  if (a == Arrival::kDuplicate) {
    if (last_command_ && last_command_->stamp().seq() == m.stamp().seq()) {
      last_command_->stamp(answer_stamp(m.stamp(), now_ns));  // the repeat's age
      commands_.publish(*last_command_);
      return;
    }
    // Not answered yet (the first one came too late): a re-send is judged afresh.
    verdict = requests_.classifier().judge_age(now_ns - m.stamp().origin_time_ns());
  }
  if (verdict == Arrival::kStale || verdict == Arrival::kTooLate) return;  // the plant has moved on
  if (m.law() <= static_cast<std::uint32_t>(msg::LAW_NARC)) {
    law_ = static_cast<msg::ControlLawId>(m.law());
  }
  // Current saturation, exactly as sim/closed_loop.cpp applies it.
  // TODO(issue 4): the supervisor/ library's command guard takes over here.
  const double u = std::clamp(m.u_ma(), -limit_ma_, limit_ma_);
  const msg::ValveCommand c =
      make_command(u, m.u_ma(), msg::COMMAND_FROM_REQUEST, answer_stamp(m.stamp(), now_ns));
  ++forwarded_;
  if (c.limited()) ++limited_;
  last_request_seq_ = m.stamp().seq();
  samples_without_request_ = 0;
  const bool first = state_ == State::kWaiting;
  state_ = State::kForwarding;
  publish_command(c);
  if (first) publish_status_locked(now_ns);
}

void SupervisorNode::on_sensor(const msg::SensorSample& m, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!is_finite(m)) {
    sensors_.on_rejected();
    return;
  }
  const Arrival a = sensors_.on_sample(m.stamp(), now_ns);
  if (a == Arrival::kStale) return;
  if (a != Arrival::kDuplicate) {
    newest_sensor_ = m;
    newest_sensor_arrival_ns_ = now_ns;
  }
  if (state_ == State::kSafe) {
    answer_safe(now_ns);
    return;
  }
  if (a == Arrival::kDuplicate || state_ != State::kForwarding || settings_.lockstep) return;
  // Sample k arrives before its own request: one pending sample is normal.
  if (++samples_without_request_ > settings_.max_missed_requests) {
    go_safe(at_time("controller stale: no usable valve request for " +
                        std::to_string(samples_without_request_ - 1) + " samples",
                    m.stamp().sample_time_s()),
            now_ns);
  }
}

void SupervisorNode::on_request_liveliness(bool alive, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (alive) return;
  requests_.on_liveliness_lost();
  if (state_ == State::kForwarding) {
    const double t = newest_sensor_ ? newest_sensor_->stamp().sample_time_s() : 0.0;
    go_safe(at_time("controller lost: liveliness of ehs/valve_request expired", t), now_ns);
  }
}

void SupervisorNode::on_request_deadline(std::uint64_t total, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  requests_.on_deadline_missed(total);
}

void SupervisorNode::poll(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (state_ != State::kForwarding || !settings_.lockstep || !newest_sensor_ ||
      !last_request_seq_) {
    return;
  }
  const bool pending = newest_sensor_->stamp().seq() > *last_request_seq_;
  if (pending && now_ns - newest_sensor_arrival_ns_ > settings_.stall_ns) {
    go_safe(at_time("controller stalled: no valve request for the pending sample",
                    newest_sensor_->stamp().sample_time_s()),
            now_ns);
  }
}

void SupervisorNode::enter_safe_state(const std::string& reason, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (state_ != State::kSafe) go_safe(reason, now_ns);
}

void SupervisorNode::go_safe(const std::string& reason, std::int64_t now_ns) {
  state_ = State::kSafe;
  reason_ = reason;
  answer_safe(now_ns);
  publish_status_locked(now_ns);
}

void SupervisorNode::answer_safe(std::int64_t now_ns) {
  if (!newest_sensor_) return;
  const msg::SampleStamp stamp = answer_stamp(newest_sensor_->stamp(), now_ns);
  if (last_command_ && last_command_->stamp().seq() == stamp.seq() &&
      last_command_->source() == static_cast<std::uint32_t>(msg::COMMAND_SAFE_STATE)) {
    last_command_->stamp().publish_time_ns(now_ns);  // a repeat: same answer
    commands_.publish(*last_command_);
    return;
  }
  ++safe_commands_;
  publish_command(make_command(0.0, 0.0, msg::COMMAND_SAFE_STATE, stamp));
}

void SupervisorNode::publish_status(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  publish_status_locked(now_ns);
}

void SupervisorNode::publish_status_locked(std::int64_t now_ns) {
  msg::SupervisorStatus s;
  s.publish_time_ns(now_ns);
  switch (state_) {
    case State::kWaiting: s.mode(msg::MODE_STANDBY); break;
    case State::kForwarding: s.mode(msg::MODE_RUNNING); break;
    case State::kSafe: s.mode(msg::MODE_FAULT); break;
  }
  s.active_law(law_);
  s.safe_state(state_ != State::kForwarding);
  if (newest_sensor_) {
    s.last_sample_seq(newest_sensor_->stamp().seq());
    s.last_sample_time_s(newest_sensor_->stamp().sample_time_s());
  }
  s.commands_forwarded(forwarded_);
  s.commands_limited(limited_);
  s.safe_commands(safe_commands_);
  s.fault_reason(reason_.substr(0, 255));
  status_.publish(s);
}

bool SupervisorNode::safe_state() const {
  std::lock_guard<std::mutex> lock(mu_);
  return state_ == State::kSafe;
}

std::string SupervisorNode::fault_reason() const {
  std::lock_guard<std::mutex> lock(mu_);
  return reason_;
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
