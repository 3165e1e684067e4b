#include "supervisor/supervisor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "supervisor/supervisor_config_check.h"
#include "supervisor/time_text.h"

namespace ehs::supervisor {
namespace {

const config::SupervisorConfig& checked(const config::SupervisorConfig& c) {
  check_supervisor_config(c, "SupervisorConfig");
  return c;
}

std::vector<std::string> laws_of(const config::SupervisorConfig& c) {
  if (c.law_size() == 0) return built_in_laws();
  return {c.law().begin(), c.law().end()};
}

}  // namespace

Supervisor::Supervisor(const config::SupervisorConfig& config, double current_limit_ma)
    : config_(checked(config)),
      laws_(laws_of(config)),
      saturation_(current_limit_ma),
      slew_(config.slew_rate()),
      stroke_(config.stroke()),
      pressure_(config.pressure()),
      requests_(config.request(), current_limit_ma),
      measurement_(config.measurement_timeout_s()),
      misses_(config.miss_policy()),
      fallback_(config.fallback_hold()) {
  state_.active_law = config.initial_law();
  state_.mode_reason = "waiting for a valid plant measurement";
}

void Supervisor::force_running(std::string law) {
  if (std::find(laws_.begin(), laws_.end(), law) == laws_.end()) {
    throw std::invalid_argument("force_running: unknown law '" + law + "'");
  }
  MachineStep ms = force_run(state_, law, last_t_.value_or(0.0));
  state_ = std::move(ms.next);
  out_text_stale_ = true;
  misses_.reset();
}

Mode Supervisor::auto_run(std::string law, const RunJoin& join) {
  if (std::find(laws_.begin(), laws_.end(), law) == laws_.end()) {
    throw std::invalid_argument("auto_run: unknown law '" + law + "'");
  }
  if (!std::isfinite(join.first_sample_t) || !std::isfinite(join.join_window_s)) {
    throw std::invalid_argument("auto_run: first sample time or join window is not finite");
  }
  MachineStep ms = ehs::supervisor::auto_run(state_, law, join);
  state_ = std::move(ms.next);
  out_text_stale_ = true;
  if (ms.started_running) misses_.reset();
  return state_.mode;
}

void Supervisor::restart_plant() {
  last_t_.reset();
  requests_.restart();
  measurement_.reset();
  last_valid_request_.reset();
  hold_position_m_.reset();
  misses_.reset();
  degraded_ = false;
  last_u_ma_ = 0.0;
}

std::string Supervisor::requests_detail(double now) const {
  std::string s = "no valid valve request within " +
                  std::to_string(static_cast<long long>(std::lround(requests_.max_age_s() * 1e6))) +
                  " us of " + time_text(now);
  s += last_valid_request_ ? " (last valid answered " + time_text(last_valid_request_->t) + ")"
                           : " (none received yet)";
  if (last_rejection_) s += ", last rejected as " + std::string(to_string(*last_rejection_));
  return s;
}

std::string Supervisor::misses_detail() const {
  std::string s = std::to_string(misses_.consecutive()) +
                  " consecutive valve requests missing or rejected";
  if (last_rejection_) s += " (last rejected as " + std::string(to_string(*last_rejection_)) + ")";
  return s;
}

LimitedValue Supervisor::limit_safety(double u_ma) {
  bool limited = false;
  LimitedValue v{u_ma, false};
  if (const auto& m = measurement_.newest()) {
    v = stroke_.enforce(v.u_ma, m->x1, m->x2);
    out_.counters.stroke_limited += v.limited ? 1 : 0;
    limited = limited || v.limited;
    v = pressure_.enforce(v.u_ma, m->p1, m->p2);
    out_.counters.pressure_limited += v.limited ? 1 : 0;
    limited = limited || v.limited;
  } else {
    v = {0.0, u_ma != 0.0};  // nothing to judge the command by
  }
  v = saturation_.enforce(v.u_ma);
  out_.counters.saturated += v.limited ? 1 : 0;
  return {v.u_ma, limited || v.limited};
}

LimitedValue Supervisor::limit_request(double u_ma, double dt_s) {
  const LimitedValue slewed = slew_.enforce(u_ma, last_u_ma_, dt_s);
  out_.counters.slew_limited += slewed.limited ? 1 : 0;
  const LimitedValue v = limit_safety(slewed.u_ma);
  return {v.u_ma, slewed.limited || v.limited};
}

const SupervisorOutput& Supervisor::step(const SupervisorInput& in) {
  if (!std::isfinite(in.t)) throw std::invalid_argument("Supervisor::step: t is not finite");
  if (last_t_ && in.t < *last_t_) {
    throw std::invalid_argument("Supervisor::step: t went back from " + time_text(*last_t_) +
                                " to " + time_text(in.t));
  }
  ++out_.counters.steps;
  // out_ is reused: every field below is set for this step (the strings at
  // the end, only when they changed).
  SupervisorOutput& out = out_;
  out.t = in.t;
  out.u_ma = 0.0;
  out.requested_u_ma = 0.0;
  out.limited = false;
  out.source = CommandSource::kIdle;
  out.request_rejected.reset();

  // 1. Validate what arrived.
  if (in.measurement) {
    if (const auto r = measurement_.update(*in.measurement)) {
      ++(*r == MeasurementRejection::kNonFinite ? out_.counters.measurements_non_finite
                                                 : out_.counters.measurements_out_of_order);
    }
  }
  // The service's wall-clock verdict overrides plant time (a dead plant's
  // time stands still, so its newest sample never ages).
  const bool measurement_valid = measurement_.valid_at(in.t) && in.plant_lost.empty();

  bool fresh = false;
  if (in.request) {
    if (const auto r = requests_.check(*in.request, in.t)) {
      ++out_.counters.requests_rejected[static_cast<std::size_t>(*r)];
      out.request_rejected = r;
      last_rejection_ = r;
    } else {
      fresh = true;
      last_valid_request_ = *in.request;
      ++out_.counters.requests_accepted;
    }
  }
  const bool requests_fresh =
      last_valid_request_ && std::fabs(in.t - last_valid_request_->t) <= requests_.max_age_s();

  // 2. Misses count only while RUNNING.
  MachineInputs mi;
  MissPhase phase = MissPhase::kFresh;
  if (state_.mode == Mode::kRunning) {
    phase = misses_.record(fresh);
    if (!fresh) ++out_.counters.missed_requests;
    if (phase == MissPhase::kEscalate) {
      mi.missed = config_.miss_policy().escalation() == config::MissPolicy::HOLD
                      ? MissEscalation::kHold
                      : MissEscalation::kFault;
      mi.missed_detail = misses_detail();
    }
  }

  // 3. The mode machine.
  mi.t = in.t;
  mi.measurement_valid = measurement_valid;
  mi.controller_alive = in.controller_alive && in.filter_lost.empty();
  mi.plant_lost = in.plant_lost;
  mi.filter_lost = in.filter_lost;
  mi.requests_fresh = requests_fresh;
  if (in.command && !requests_fresh) mi.requests_detail = requests_detail(in.t);
  mi.command = in.command;
  mi.known_laws = &laws_;
  MachineEffects ms = advance(state_, mi);
  if (!ms.fired.empty()) out_text_stale_ = true;
  if (ms.ack) {
    ++(ms.ack->accepted ? out_.counters.commands_accepted : out_.counters.commands_rejected);
  }
  if (ms.new_fault) ++out_.counters.faults_latched;
  if (ms.started_running) {
    misses_.reset();
    phase = fresh ? MissPhase::kFresh : MissPhase::kHoldLast;  // start's guard saw a fresh one
  }

  const bool was_degraded = degraded_;
  degraded_ = state_.mode == Mode::kRunning && phase == MissPhase::kSafe;
  const bool capture = (degraded_ && !was_degraded) ||
                       (ms.entered_safe_state && !(was_degraded && hold_position_m_));
  if (capture) {
    hold_position_m_ = measurement_valid ? std::optional<double>(measurement_.newest()->x1)
                                         : std::nullopt;
  }

  // 4. The command by mode, 5. through the limits.
  const auto safe_state = [&]() {
    ++out_.counters.safe_commands;
    if (config_.safe_state() == config::SupervisorConfig::POSITION_HOLD && measurement_valid &&
        hold_position_m_) {
      const auto& m = *measurement_.newest();
      out.source = CommandSource::kPositionHold;
      const LimitedValue v = limit_safety(fallback_.command(*hold_position_m_, m.x1, m.x2));
      out.u_ma = v.u_ma;
      out.limited = v.limited;
    } else {
      out.source = CommandSource::kSafeNull;
      out.u_ma = 0.0;
    }
  };
  switch (state_.mode) {
    case Mode::kInit:
    case Mode::kStandby:
    case Mode::kArmed:
      out.source = CommandSource::kIdle;
      break;
    case Mode::kEstop:
      ++out_.counters.safe_commands;
      out.source = CommandSource::kSafeNull;
      break;
    case Mode::kHold:
    case Mode::kFault:
      safe_state();
      break;
    case Mode::kRunning:
      if (phase == MissPhase::kSafe) {
        safe_state();
      } else {
        const double requested = last_valid_request_ ? last_valid_request_->u_ma : 0.0;
        if (phase == MissPhase::kHoldLast) ++out_.counters.held_commands;
        out.source = phase == MissPhase::kFresh ? CommandSource::kRequest
                                                : CommandSource::kHeldRequest;
        const LimitedValue v = limit_request(requested, last_t_ ? in.t - *last_t_ : 0.0);
        out.requested_u_ma = requested;
        out.u_ma = v.u_ma;
        out.limited = v.limited;
      }
      break;
  }
  if (state_.mode != Mode::kRunning && !is_latched(state_.mode) && state_.mode != Mode::kHold) {
    hold_position_m_.reset();
  }

  last_t_ = in.t;
  last_u_ma_ = out.u_ma;
  out.mode = state_.mode;
  out.ack = std::move(ms.ack);
  out.new_fault = std::move(ms.new_fault);
  if (out_text_stale_) {
    out.active_law = state_.active_law;
    if (state_.latched) {
      out.fault_reason = state_.latched->detail;
    } else {
      out.fault_reason.clear();
    }
    out.mode_reason = state_.mode_reason;
    out_text_stale_ = false;
  }
  out.consecutive_misses = misses_.consecutive();
  return out;
}

}  // namespace ehs::supervisor
