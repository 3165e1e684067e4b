#include "supervisor/rig_supervisor.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "supervisor/time_text.h"

namespace ehs::supervisor {
namespace {

// Lockstep has no period: a plant or filter that a loaded host paused for
// tens of milliseconds is late, not lost (seen: a false "plant lost" after
// 11.7 ms at load 9), so there every producer gets at least the controller's
// bound, lockstep_stall_timeout_s. Real time keeps the periods alone.
LoopWatchdogSettings watchdog_settings(const config::SupervisorConfig& c,
                                       const RigTimingSettings& t) {
  const auto& w = c.loop_watchdog();
  const std::int64_t floor_ns = t.lockstep ? t.stall_ns : 0;
  const auto bound = [&](std::uint32_t periods) {
    return std::max(static_cast<std::int64_t>(periods) * t.period_ns, floor_ns);
  };
  const std::int64_t plant_lost_ns = bound(w.plant_lost_periods());
  const std::int64_t pending_lost_ns =
      t.lockstep && t.resend_ns > 0
          ? std::max(plant_lost_ns, static_cast<std::int64_t>(w.plant_lost_resends()) * t.resend_ns)
          : 0;
  return {t.lockstep,      t.period_ns, plant_lost_ns, bound(w.filter_lost_periods()),
          t.samples,       pending_lost_ns};
}

}  // namespace

RigPhase next_phase(RigPhase phase, RigEvent event) {
  if (phase == RigPhase::kStopped) return phase;
  switch (event) {
    case RigEvent::kStop:
      return RigPhase::kStopped;
    case RigEvent::kFirstSampleFromStart:
      return phase == RigPhase::kAwaitingFirstSample ? RigPhase::kAwaitingFirstRequest : phase;
    case RigEvent::kFirstSampleLate:
      return phase == RigPhase::kAwaitingFirstSample ? RigPhase::kOperated : phase;
    case RigEvent::kFirstRequest:
      return phase == RigPhase::kAwaitingFirstRequest || phase == RigPhase::kOperated
                 ? RigPhase::kStarted
                 : phase;
  }
  return phase;
}

RigSupervisor::RigSupervisor(const config::SupervisorConfig& config, double current_limit_ma,
                             const RigTimingSettings& timing, RigStart start,
                             std::string default_law, RigOutputs& out)
    : sup_(config, current_limit_ma),
      timing_(timing),
      out_(out),
      watchdog_(watchdog_settings(config, timing)),
      phase_(start == RigStart::kOperated ? RigPhase::kOperated : RigPhase::kAwaitingFirstSample),
      request_law_(std::move(default_law)) {}

std::string RigSupervisor::with_verdict(const FaultRecord& f) const {
  if (f.cause != FaultCause::kControllerLost || controller_verdict_.empty()) return f.detail;
  return f.detail + " (" + controller_verdict_ + ")";
}

void RigSupervisor::take_first_request(const Request& request, double t,
                                       std::optional<ModeCommand>& command) {
  if (request.law) request_law_ = *request.law;
  if (phase_ == RigPhase::kAwaitingFirstRequest) {
    // As ehs-sim: RUNNING with the controller's law. A late first sample
    // already went to STANDBY (first_sample), so this run was seen from its start.
    sup_.auto_run(request_law_, RunJoin{first_sample_t_.value_or(t), timing_.join_window_s});
  } else if (!command && request_law_ != sup_.state().active_law) {
    // Operated: the law the controller runs is the active one (not acknowledged).
    command = ModeCommand{0, CommandKind::kSwitchLaw, request_law_, {}};
  }
  phase_ = next_phase(phase_, RigEvent::kFirstRequest);
}

const SupervisorOutput& RigSupervisor::step(const Sensor& sample,
                                           const std::optional<Request>& request,
                                           std::int64_t now_ns) {
  SupervisorInput in;
  // The plant's time of the sample; an idle step (poll) repeats the last one.
  in.t = std::max(sample.stamp.sample_time_s, last_t_);
  in.measurement = sample.measurement;
  if (request) in.request = ValveRequest{request->u_ma, request->stamp.seq, request->stamp.sample_time_s};
  in.controller_alive = controller_alive();
  in.plant_lost = watchdog_.plant_lost().empty() ? plant_restarted_ : watchdog_.plant_lost();
  in.filter_lost = watchdog_.filter_lost();
  std::optional<Queued> in_flight;
  if (next_scheduled_ < scheduled_.size() && scheduled_[next_scheduled_].seq <= sample.stamp.seq) {
    const RigScheduledSwitch& sw = scheduled_[next_scheduled_++];
    in_flight = Queued{ModeCommand{0, CommandKind::kSwitchLaw, sw.law, CommandSender{"scenario", ""},
                                   /*scheduled=*/true},
                       !sw.keep_estimates};
    in.command = in_flight->command;
  } else if (!queued_.empty() && !waits_for_request(queued_.front(), request.has_value(), now_ns)) {
    in_flight = std::move(queued_.front());
    queued_.pop_front();
    in.command = in_flight->command;
  }
  if (request && phase_ != RigPhase::kStarted) take_first_request(*request, in.t, in.command);
  const Mode before = sup_.mode();
  const SupervisorOutput& out = sup_.step(in);
  plant_restarted_.clear();  // one step: latched now (RUNNING, HOLD) or moot
  last_t_ = in.t;
  last_step_wall_ns_ = now_ns;
  stepped_seq_ = std::max(stepped_seq_.value_or(0), sample.stamp.seq);
  last_source_ = out.source;
  consecutive_misses_ = out.consecutive_misses;
  bool changed = out.mode != before;
  if (out.new_fault) {
    std::string line = time_text(out.new_fault->t) + ": " + with_verdict(*out.new_fault);
    // A fault an operator's command latched names who sent it: the client
    // it claims to be and the participant it came from.
    if (!out.new_fault->sender.empty()) {
      line += " (command from " + describe(out.new_fault->sender) + ")";
    }
    fault_history_.push_back(line);
    if (fault_history_.size() > kFaultHistoryLength) fault_history_.pop_front();
    changed = true;
  }
  if (out.ack && in_flight) {
    handled(*in_flight, *out.ack, now_ns);
    changed = true;
  }
  if (changed) out_.status_changed(now_ns);
  return out;
}

bool RigSupervisor::waits_for_request(const Queued& q, bool has_request,
                                      std::int64_t now_ns) const {
  // A miss step (the loop a period late on a slow host) would refuse it as
  // "no valid valve request", though the next request is a period away.
  // Only a start alone in the queue waits: an estop behind it never does.
  return q.command.kind == CommandKind::kStart && queued_.size() == 1 && !has_request &&
         now_ns - q.arrival_ns < kIdleCommandWaitNs;
}

void RigSupervisor::handled(const Queued& q, const CommandAck& ack, std::int64_t now_ns) {
  if (ack.accepted && ack.kind == CommandKind::kSwitchLaw) {
    ++law_switches_;
    reset_estimates_ = q.reset_estimates;
  }
  seen_commands_.answered(q.command.sender.client, ack.request_id,
                          LoggedAck{ack.accepted, ack.reason, ack.mode_after});
  out_.ack(RigAck{ack.request_id, q.command.sender.client, ack.accepted, ack.reason,
                  ack.mode_after},
           now_ns);
}

void RigSupervisor::step_and_answer(const Sensor& sample, const std::optional<Request>& request,
                                    const LoopStamp& answer, bool answer_held,
                                    std::int64_t now_ns) {
  const SupervisorOutput& out = step(sample, request, now_ns);
  if (out.source == CommandSource::kHeldRequest && !answer_held) return;
  if (is_from_request(out.source)) ++forwarded_;
  if (out.limited) ++limited_;
  send(RigValveCommand{answer, out.u_ma, out.requested_u_ma, out.source, out.limited}, now_ns);
}

void RigSupervisor::send(const RigValveCommand& c, std::int64_t now_ns) {
  last_sent_ = c;
  emit(c, now_ns);
}

void RigSupervisor::emit(const RigValveCommand& c, std::int64_t now_ns) {
  watchdog_.on_answered(c.stamp.seq, now_ns);
  out_.command(c, now_ns);
}

bool RigSupervisor::pending() const {
  return newest_ && (!stepped_seq_ || *stepped_seq_ < newest_->stamp.seq);
}

void RigSupervisor::answer_pending(std::int64_t now_ns) {
  settle_late(now_ns);
  step_and_answer(*newest_, std::nullopt, newest_->stamp, true, now_ns);
}

void RigSupervisor::on_request(const RequestArrival& r, std::int64_t now_ns) {
  if (phase_ == RigPhase::kStopped) return;
  stalled_ = false;  // it answers again (the latched fault stays until reset)
  if (r.finite) {
    if (r.repeat && last_sent_ && last_sent_->stamp.seq == r.stamp.seq) {
      last_sent_->stamp = r.stamp;  // a re-send: the answer already given
      emit(*last_sent_, now_ns);
      return;
    }
    if (r.too_late) return;  // the plant moved on
  }
  // A non-finite request is paired all the same: the supervisor rejects it
  // and counts it as missing.
  const std::uint64_t seq = r.stamp.seq;
  if (stepped_seq_ && seq <= *stepped_seq_) return;  // that sample was stepped without it
  const Request request{r.stamp, r.u_ma, r.law};
  if (!newest_ || seq > newest_->stamp.seq) {
    waiting_ = request;  // its sensor sample is on the way: step it then, with its measurement
    return;
  }
  if (seq < newest_->stamp.seq) {
    step_late(request, now_ns);  // still waiting for it, or overtaken: counted as missed
    return;
  }
  settle_late(now_ns);
  step_and_answer(*newest_, request, r.stamp, true, now_ns);
}

void RigSupervisor::first_sample(double t, std::int64_t now_ns) {
  first_sample_t_ = t;
  if (phase_ != RigPhase::kAwaitingFirstSample) return;
  const RunJoin join{t, timing_.join_window_s};
  if (join.from_start()) {
    phase_ = next_phase(phase_, RigEvent::kFirstSampleFromStart);
    return;
  }
  // Joined a running loop: STANDBY now (the library's row), never auto-run.
  // The law is not used by that row; the active one is always known.
  sup_.auto_run(sup_.state().active_law, join);
  phase_ = next_phase(phase_, RigEvent::kFirstSampleLate);
  out_.status_changed(now_ns);
}

void RigSupervisor::on_sensor(const SensorArrival& s, std::int64_t now_ns) {
  watchdog_.on_sensor(s.stamp.seq, now_ns);
  if (s.repeat) {
    // A lockstep re-send that this class answered itself (safe state): the same answer.
    if ((phase_ == RigPhase::kStopped || answers_alone()) && last_sent_ &&
        last_sent_->stamp.seq == s.stamp.seq) {
      emit(*last_sent_, now_ns);
    }
    return;
  }
  const std::optional<Sensor> previous = newest_;
  newest_ = Sensor{s.stamp, s.measurement, now_ns};
  if (phase_ == RigPhase::kStopped) {
    send(RigValveCommand{s.stamp, 0.0, 0.0, CommandSource::kSafeNull, false}, now_ns);
    return;
  }
  if (!first_sample_t_) first_sample(s.stamp.sample_time_s, now_ns);
  if (!steps_samples(phase_)) return;  // auto-run from the start waits for the first request
  if (!timing_.lockstep && previous &&
      (!stepped_seq_ || *stepped_seq_ < previous->stamp.seq)) {
    // Real time: the previous sample got no usable request yet. It may wait
    // late_answer_periods more samples for a late one; past that its step is
    // a miss, and a safe or idle answer goes out for this sample.
    late_.push_back(*previous);
    while (late_.size() > timing_.late_answer_periods) {
      const Sensor missed = late_.front();
      late_.pop_front();
      step_and_answer(missed, std::nullopt, s.stamp, false, now_ns);
    }
  }
  if (waiting_ && waiting_->stamp.seq == s.stamp.seq) {
    const Request r = *waiting_;
    waiting_.reset();
    settle_late(now_ns);
    step_and_answer(*newest_, r, r.stamp, true, now_ns);
    return;
  }
  waiting_.reset();
  if (answers_alone()) answer_pending(now_ns);
}

void RigSupervisor::step_late_misses_before(std::uint64_t seq, std::int64_t now_ns) {
  while (!late_.empty() && late_.front().stamp.seq < seq) {
    const Sensor missed = late_.front();
    late_.pop_front();
    step(missed, std::nullopt, now_ns);
  }
}

void RigSupervisor::settle_late(std::int64_t now_ns) {
  step_late_misses_before(std::numeric_limits<std::uint64_t>::max(), now_ns);
}

void RigSupervisor::step_late(const Request& request, std::int64_t now_ns) {
  step_late_misses_before(request.stamp.seq, now_ns);
  if (late_.empty() || late_.front().stamp.seq != request.stamp.seq) return;  // not waiting
  const Sensor own = late_.front();
  late_.pop_front();
  step_and_answer(own, request, request.stamp, true, now_ns);
}

void RigSupervisor::on_filtered(std::uint64_t seq, std::int64_t now_ns) {
  watchdog_.on_filtered(seq, now_ns);
}

void RigSupervisor::loop_verdict(std::int64_t now_ns) {
  out_.status_changed(now_ns);
  if (watchdog_.plant_lost().empty() && watchdog_.filter_lost().empty()) return;
  if (!newest_ || !steps_samples(phase_)) return;
  // Latch now, on the newest sample again (plant time stands still).
  if (pending()) {
    answer_pending(now_ns);
  } else {
    step(*newest_, std::nullopt, now_ns);
  }
}

void RigSupervisor::on_command(const RigCommand& c, std::int64_t now_ns) {
  switch (seen_commands_.arrived(c.client, c.request_id)) {
    case CommandLog::Seen::kNew: break;
    case CommandLog::Seen::kQueued: return;  // a re-send: it will be answered once
    case CommandLog::Seen::kAnswered: {      // a re-send whose ack was lost: the same ack
      const LoggedAck a = *seen_commands_.answer(c.client, c.request_id);
      out_.ack(RigAck{c.request_id, c.client, a.accepted, a.reason, a.mode_after}, now_ns);
      return;
    }
  }
  if (c.kind >= static_cast<std::uint32_t>(kCommandKindCount)) {
    const LoggedAck a{false,
                      "unknown command kind " + std::to_string(c.kind) +
                          " (expected arm, start, hold, stop, estop, reset or switch)",
                      sup_.mode()};
    seen_commands_.answered(c.client, c.request_id, a);
    out_.ack(RigAck{c.request_id, c.client, a.accepted, a.reason, a.mode_after}, now_ns);
    return;
  }
  queued_.push_back(Queued{ModeCommand{c.request_id, static_cast<CommandKind>(c.kind), c.law,
                                       CommandSender{c.client, c.participant}},
                           c.reset_estimates, now_ns});
}

void RigSupervisor::schedule_switches(std::vector<RigScheduledSwitch> schedule) {
  scheduled_ = std::move(schedule);
  next_scheduled_ = 0;
}

void RigSupervisor::controller_lost(const std::string& verdict, std::int64_t now_ns) {
  controller_verdict_ = verdict;
  if (!steps_samples(phase_) || !pending()) return;
  answer_pending(now_ns);  // the pending sample is answered now, with the controller lost
}

void RigSupervisor::on_liveliness(bool alive, std::int64_t now_ns) {
  liveliness_ = alive;
  if (alive) return;
  const double t = newest_ ? newest_->stamp.sample_time_s : 0.0;
  controller_lost("controller lost: liveliness of ehs/valve_request expired at " + time_text(t),
                  now_ns);
}

void RigSupervisor::poll(std::int64_t now_ns) {
  if (phase_ == RigPhase::kStopped) return;
  if (watchdog_.poll(now_ns)) loop_verdict(now_ns);
  if (timing_.lockstep && !answers_alone() && phase_ == RigPhase::kStarted && stepped_seq_ &&
      pending() && watchdog_.filter_answered(newest_->stamp.seq) &&
      watchdog_.plant_sent_after(newest_->arrival_ns) &&
      now_ns - newest_->arrival_ns > timing_.stall_ns) {
    stalled_ = true;
    controller_lost("controller stalled: no valve request for the pending sample at " +
                        time_text(newest_->stamp.sample_time_s),
                    now_ns);
  }
  if (queued_.empty() || now_ns - last_step_wall_ns_ <= kIdleCommandWaitNs || !newest_ ||
      !steps_samples(phase_)) {
    return;  // auto-run: commands wait for the first request (auto_run needs INIT)
  }
  if (pending()) {
    answer_pending(now_ns);  // stepped without its request, and answered
  } else {
    step(*newest_, std::nullopt, now_ns);  // the same sample again: time stands still
  }
}

void RigSupervisor::stop(const std::string& reason, std::int64_t now_ns) {
  if (phase_ == RigPhase::kStopped) return;
  phase_ = next_phase(phase_, RigEvent::kStop);
  stop_reason_ = reason;
  if (newest_) {
    send(RigValveCommand{newest_->stamp, 0.0, 0.0, CommandSource::kSafeNull, false}, now_ns);
  }
  out_.status_changed(now_ns);
}

void RigSupervisor::restart_plant() {
  const Mode m = sup_.mode();
  if (m == Mode::kRunning || m == Mode::kHold) {  // the modes that drive the valve
    plant_restarted_ = "plant lost: a new plant run began while " +
                       std::string(to_string(m)) + " at " +
                       time_text(newest_ ? newest_->stamp.sample_time_s : 0.0);
  }
  newest_.reset();
  stepped_seq_.reset();
  waiting_.reset();
  late_.clear();
  last_sent_.reset();
  watchdog_.restart_plant();
  sup_.restart_plant();
  next_scheduled_ = 0;
  last_t_ = 0.0;
  consecutive_misses_ = 0;
}

bool RigSupervisor::safe_state() const {
  const Mode m = sup_.mode();
  return phase_ == RigPhase::kStopped || m == Mode::kHold || is_latched(m) ||
         (m == Mode::kRunning && is_safe(last_source_));
}

std::string RigSupervisor::fault_reason() const {
  const MachineState& s = sup_.state();
  if (s.latched) return with_verdict(*s.latched);
  if (phase_ == RigPhase::kStopped) return stop_reason_;
  if (s.mode == Mode::kHold) return s.mode_reason;
  if (s.mode == Mode::kRunning && is_safe(last_source_)) {
    return "controller stale: " + std::to_string(consecutive_misses_) +
           " consecutive valve requests missing or rejected at " + time_text(last_t_) +
           "; safe state until a fresh request";
  }
  return "";
}

std::string RigSupervisor::mode_reason() const {
  return phase_ == RigPhase::kStopped ? stop_reason_ : sup_.state().mode_reason;
}

RigStatus RigSupervisor::status() const {
  RigStatus s;
  s.mode = sup_.mode();
  s.active_law = sup_.state().active_law;
  s.request_law = request_law_;
  s.safe_state = safe_state();
  if (newest_) s.newest_sample = newest_->stamp;
  s.commands_forwarded = forwarded_;
  s.commands_limited = limited_;
  s.counters = sup_.counters();
  s.fault_reason = fault_reason();
  s.mode_reason = mode_reason();
  s.law_switches = law_switches_;
  s.reset_estimates = reset_estimates_;
  s.consecutive_misses = consecutive_misses_;
  for (const std::string& f : fault_history_) s.fault_history += f + "\n";
  return s;
}

}  // namespace ehs::supervisor
