#include "services/recorder/topic_records.h"

#include <stdexcept>
#include <string>

#include "services/topics/conversions.h"

namespace ehs::services::recorder {
namespace {

// The recording schema mirrors the DDS enums value for value, so a cast is
// the conversion; these fail the build if either side is reordered.
static_assert(static_cast<int>(msg::MODE_INIT) == recording::MODE_INIT);
static_assert(static_cast<int>(msg::MODE_STANDBY) == recording::MODE_STANDBY);
static_assert(static_cast<int>(msg::MODE_ARMED) == recording::MODE_ARMED);
static_assert(static_cast<int>(msg::MODE_RUNNING) == recording::MODE_RUNNING);
static_assert(static_cast<int>(msg::MODE_HOLD) == recording::MODE_HOLD);
static_assert(static_cast<int>(msg::MODE_FAULT) == recording::MODE_FAULT);
static_assert(static_cast<int>(msg::MODE_ESTOP) == recording::MODE_ESTOP);
static_assert(recording::SupervisorMode_MAX == recording::MODE_ESTOP);

static_assert(static_cast<int>(msg::MODE_CMD_ARM) == recording::CMD_ARM);
static_assert(static_cast<int>(msg::MODE_CMD_START) == recording::CMD_START);
static_assert(static_cast<int>(msg::MODE_CMD_HOLD) == recording::CMD_HOLD);
static_assert(static_cast<int>(msg::MODE_CMD_STOP) == recording::CMD_STOP);
static_assert(static_cast<int>(msg::MODE_CMD_ESTOP) == recording::CMD_ESTOP);
static_assert(static_cast<int>(msg::MODE_CMD_RESET) == recording::CMD_RESET);
static_assert(static_cast<int>(msg::MODE_CMD_SWITCH_LAW) == recording::CMD_SWITCH_LAW);
static_assert(recording::ModeCommandKind_MAX == recording::CMD_SWITCH_LAW);

static_assert(static_cast<int>(msg::LIFECYCLE_CONFIGURED) == recording::LIFECYCLE_CONFIGURED);
static_assert(static_cast<int>(msg::LIFECYCLE_ACTIVE) == recording::LIFECYCLE_ACTIVE);
static_assert(static_cast<int>(msg::LIFECYCLE_INACTIVE) == recording::LIFECYCLE_INACTIVE);
static_assert(static_cast<int>(msg::LIFECYCLE_FINISHED) == recording::LIFECYCLE_FINISHED);
static_assert(static_cast<int>(msg::LIFECYCLE_FAILED) == recording::LIFECYCLE_FAILED);
static_assert(recording::LifecycleState_MAX == recording::LIFECYCLE_FAILED);

constexpr std::size_t kThetaSize = 9;  // msg::ValveRequest::theta (model doc eq. 4)

std::string law_text(std::uint32_t id) {
  if (id > msg::LAW_NARC) {
    throw std::invalid_argument("control law id " + std::to_string(id) +
                                " is not a ControlLawId (0..2)");
  }
  return std::string(law_name(static_cast<msg::ControlLawId>(id)));
}

msg::ControlLawId law_of(const std::string& name) {
  const auto id = law_id(name);
  if (!id) throw std::invalid_argument("unknown control law \"" + name + "\" in a record");
  return *id;
}

template <class R>
void set_stamp(R& r, const msg::SampleStamp& s) {
  r.set_seq(s.seq());
  r.set_t(s.sample_time_s());
  r.set_origin_time_ns(s.origin_time_ns());
  r.set_publish_time_ns(s.publish_time_ns());
}

template <class R>
msg::SampleStamp stamp_of(const R& r) {
  msg::SampleStamp s;
  s.seq(r.seq());
  s.sample_time_s(r.t());
  s.origin_time_ns(r.origin_time_ns());
  s.publish_time_ns(r.publish_time_ns());
  return s;
}

template <class R, class M>
R state_record(const M& m) {
  R r;
  set_stamp(r, m.stamp());
  r.set_x1(m.x1());
  r.set_x2(m.x2());
  r.set_p1(m.p1());
  r.set_p2(m.p2());
  return r;
}

template <class M, class R>
M state_msg(const R& r) {
  M m;
  m.stamp(stamp_of(r));
  m.x1(r.x1());
  m.x2(r.x2());
  m.p1(r.p1());
  m.p2(r.p2());
  return m;
}

}  // namespace

recording::SensorSample to_record(const msg::SensorSample& m) {
  return state_record<recording::SensorSample>(m);
}

recording::FilteredState to_record(const msg::FilteredState& m) {
  return state_record<recording::FilteredState>(m);
}

recording::ValveRequest to_record(const msg::ValveRequest& m) {
  recording::ValveRequest r;
  set_stamp(r, m.stamp());
  r.set_law(law_text(m.law()));
  r.set_u_ma(m.u_ma());
  r.set_u_unsaturated_ma(m.u_unsaturated_ma());
  r.set_xd(m.xd());
  r.set_xd1(m.xd1());
  r.set_z1(m.z1());
  r.set_z2(m.z2());
  r.set_z3(m.z3());
  r.set_dhat(m.dhat());
  r.set_k3(m.k3());
  r.set_xb3dot_hat(m.xb3dot_hat());
  for (const double a : m.theta()) r.add_theta(a);
  return r;
}

recording::ValveCommand to_record(const msg::ValveCommand& m, msg::SupervisorMode mode) {
  recording::ValveCommand r;
  set_stamp(r, m.stamp());
  r.set_u_ma(m.u_ma());
  r.set_requested_u_ma(m.requested_u_ma());
  r.set_limited(m.limited());
  r.set_safe_state(m.source() == msg::COMMAND_SAFE_STATE);
  r.set_mode(static_cast<recording::SupervisorMode>(mode));
  return r;
}

recording::SupervisorStatus to_record(const msg::SupervisorStatus& m) {
  recording::SupervisorStatus r;
  r.set_seq(m.last_sample_seq());
  r.set_t(m.last_sample_time_s());
  r.set_publish_time_ns(m.publish_time_ns());
  r.set_mode(static_cast<recording::SupervisorMode>(m.mode()));
  r.set_active_law(law_text(m.active_law()));
  r.set_safe_state(m.safe_state());
  r.set_commands_forwarded(m.commands_forwarded());
  r.set_commands_limited(m.commands_limited());
  r.set_safe_commands(m.safe_commands());
  r.set_fault_reason(m.fault_reason().to_string());
  r.set_mode_reason(m.mode_reason().to_string());
  r.set_law_switches(m.law_switches());
  r.set_reset_estimates(m.reset_estimates());
  r.set_consecutive_misses(m.consecutive_misses());
  r.set_missed_requests(m.missed_requests());
  r.set_held_commands(m.held_commands());
  r.set_rejected_non_finite(m.rejected_non_finite());
  r.set_rejected_out_of_range(m.rejected_out_of_range());
  r.set_rejected_other(m.rejected_other());
  r.set_stroke_limited(m.stroke_limited());
  r.set_pressure_limited(m.pressure_limited());
  r.set_commands_accepted(m.commands_accepted());
  r.set_commands_rejected(m.commands_rejected());
  r.set_faults_latched(m.faults_latched());
  r.set_fault_history(m.fault_history().to_string());
  return r;
}

recording::ModeCommand to_record(const msg::ModeCommand& m, double t) {
  recording::ModeCommand r;
  r.set_request_id(m.request_id());
  r.set_t(t);
  r.set_publish_time_ns(m.publish_time_ns());
  r.set_client(m.client().to_string());
  r.set_command(static_cast<recording::ModeCommandKind>(m.command()));
  r.set_law(law_text(m.law()));
  r.set_reset_estimates(m.reset_estimates());
  return r;
}

recording::ModeAck to_record(const msg::ModeAck& m, double t) {
  recording::ModeAck r;
  r.set_request_id(m.request_id());
  r.set_t(t);
  r.set_publish_time_ns(m.publish_time_ns());
  r.set_client(m.client().to_string());
  r.set_accepted(m.accepted());
  r.set_reason(m.reason().to_string());
  r.set_mode_after(static_cast<recording::SupervisorMode>(m.mode_after()));
  return r;
}

recording::TimingStats to_record(const msg::TimingStats& m, double t) {
  recording::TimingStats r;
  r.set_t(t);
  r.set_publish_time_ns(m.publish_time_ns());
  r.set_service(m.service().to_string());
  r.set_topic(m.topic().to_string());
  r.set_final_report(m.final_report());
  r.set_received(m.received());
  r.set_on_time(m.on_time());
  r.set_late(m.late());
  r.set_too_late(m.too_late());
  r.set_lost(m.lost());
  r.set_duplicate(m.duplicate());
  r.set_watchdog_misses(m.watchdog_misses());
  r.set_deadline_misses(m.deadline_misses());
  r.set_liveliness_lost(m.liveliness_lost());
  r.set_overruns(m.overruns());
  r.set_latency_p50_us(m.latency_p50_us());
  r.set_latency_p99_us(m.latency_p99_us());
  r.set_latency_p999_us(m.latency_p999_us());
  r.set_latency_max_us(m.latency_max_us());
  r.set_rejected(m.rejected());
  return r;
}

recording::ServiceState to_record(const msg::ServiceState& m, double t) {
  recording::ServiceState r;
  r.set_t(t);
  r.set_publish_time_ns(m.publish_time_ns());
  r.set_service(m.service().to_string());
  r.set_pid(m.pid());
  r.set_state(static_cast<recording::LifecycleState>(m.state()));
  r.set_detail(m.detail().to_string());
  return r;
}

msg::SensorSample to_msg(const recording::SensorSample& r) {
  return state_msg<msg::SensorSample>(r);
}

msg::FilteredState to_msg(const recording::FilteredState& r) {
  return state_msg<msg::FilteredState>(r);
}

msg::ValveRequest to_msg(const recording::ValveRequest& r) {
  if (static_cast<std::size_t>(r.theta_size()) != kThetaSize) {
    throw std::invalid_argument("valve request record with " + std::to_string(r.theta_size()) +
                                " estimates (expected 9)");
  }
  msg::ValveRequest m;
  m.stamp(stamp_of(r));
  m.law(law_of(r.law()));
  m.u_ma(r.u_ma());
  m.u_unsaturated_ma(r.u_unsaturated_ma());
  m.xd(r.xd());
  m.xd1(r.xd1());
  m.z1(r.z1());
  m.z2(r.z2());
  m.z3(r.z3());
  m.dhat(r.dhat());
  m.k3(r.k3());
  m.xb3dot_hat(r.xb3dot_hat());
  for (std::size_t i = 0; i < kThetaSize; ++i) m.theta()[i] = r.theta(static_cast<int>(i));
  return m;
}

msg::ValveCommand to_msg(const recording::ValveCommand& r) {
  msg::ValveCommand m;
  m.stamp(stamp_of(r));
  m.u_ma(r.u_ma());
  m.requested_u_ma(r.requested_u_ma());
  m.limited(r.limited());
  m.source(r.safe_state() ? msg::COMMAND_SAFE_STATE : msg::COMMAND_FROM_REQUEST);
  return m;
}

msg::SupervisorStatus to_msg(const recording::SupervisorStatus& r) {
  msg::SupervisorStatus m;
  m.publish_time_ns(r.publish_time_ns());
  m.mode(static_cast<msg::SupervisorMode>(r.mode()));
  m.active_law(law_of(r.active_law()));
  m.safe_state(r.safe_state());
  m.last_sample_seq(r.seq());
  m.last_sample_time_s(r.t());
  m.commands_forwarded(r.commands_forwarded());
  m.commands_limited(r.commands_limited());
  m.safe_commands(r.safe_commands());
  m.fault_reason(r.fault_reason());
  m.mode_reason(r.mode_reason());
  m.law_switches(r.law_switches());
  m.reset_estimates(r.reset_estimates());
  m.consecutive_misses(r.consecutive_misses());
  m.missed_requests(r.missed_requests());
  m.held_commands(r.held_commands());
  m.rejected_non_finite(r.rejected_non_finite());
  m.rejected_out_of_range(r.rejected_out_of_range());
  m.rejected_other(r.rejected_other());
  m.stroke_limited(r.stroke_limited());
  m.pressure_limited(r.pressure_limited());
  m.commands_accepted(r.commands_accepted());
  m.commands_rejected(r.commands_rejected());
  m.faults_latched(r.faults_latched());
  m.fault_history(r.fault_history());
  return m;
}

msg::ModeCommand to_msg(const recording::ModeCommand& r) {
  msg::ModeCommand m;
  m.request_id(r.request_id());
  m.client(r.client());
  m.command(static_cast<msg::ModeCommandKind>(r.command()));
  m.law(law_of(r.law()));
  m.publish_time_ns(r.publish_time_ns());
  m.reset_estimates(r.reset_estimates());
  return m;
}

msg::ModeAck to_msg(const recording::ModeAck& r) {
  msg::ModeAck m;
  m.request_id(r.request_id());
  m.client(r.client());
  m.accepted(r.accepted());
  m.reason(r.reason());
  m.mode_after(static_cast<msg::SupervisorMode>(r.mode_after()));
  m.publish_time_ns(r.publish_time_ns());
  return m;
}

msg::TimingStats to_msg(const recording::TimingStats& r) {
  msg::TimingStats m;
  m.service(r.service());
  m.topic(r.topic());
  m.publish_time_ns(r.publish_time_ns());
  m.final_report(r.final_report());
  m.received(r.received());
  m.on_time(r.on_time());
  m.late(r.late());
  m.too_late(r.too_late());
  m.lost(r.lost());
  m.duplicate(r.duplicate());
  m.watchdog_misses(r.watchdog_misses());
  m.deadline_misses(r.deadline_misses());
  m.liveliness_lost(r.liveliness_lost());
  m.overruns(r.overruns());
  m.latency_p50_us(r.latency_p50_us());
  m.latency_p99_us(r.latency_p99_us());
  m.latency_p999_us(r.latency_p999_us());
  m.latency_max_us(r.latency_max_us());
  m.rejected(r.rejected());
  return m;
}

msg::ServiceState to_msg(const recording::ServiceState& r) {
  msg::ServiceState m;
  m.service(r.service());
  m.pid(r.pid());
  m.state(static_cast<msg::LifecycleState>(r.state()));
  m.detail(r.detail());
  m.publish_time_ns(r.publish_time_ns());
  return m;
}

}  // namespace ehs::services::recorder
