#include "services/topics/conversions.h"

#include <cmath>

#include "services/topics/command_source.h"

namespace ehs::services {
namespace {

bool finite_stamp(const msg::SampleStamp& s) { return std::isfinite(s.sample_time_s()); }

}  // namespace

msg::SampleStamp answer_stamp(const msg::SampleStamp& upstream, std::int64_t publish_ns) {
  msg::SampleStamp s = upstream;
  s.publish_time_ns(publish_ns);
  return s;
}

msg::SensorSample to_msg(const plant::SensorSample& s, std::int64_t publish_ns,
                         std::uint64_t run_id) {
  msg::SensorSample m;
  m.stamp().run_id(run_id);
  m.stamp().seq(s.seq);
  m.stamp().sample_time_s(s.t);
  m.stamp().origin_time_ns(publish_ns);
  m.stamp().publish_time_ns(publish_ns);
  m.x1(s.x1);
  m.x2(s.x2);
  m.p1(s.p1);
  m.p2(s.p2);
  return m;
}

plant::SensorSample from_msg(const msg::SensorSample& m) {
  plant::SensorSample s;
  s.seq = m.stamp().seq();
  s.t = m.stamp().sample_time_s();
  s.x1 = m.x1();
  s.x2 = m.x2();
  s.p1 = m.p1();
  s.p2 = m.p2();
  return s;
}

msg::FilteredState to_msg(const control::FilteredState& f, const msg::SampleStamp& stamp) {
  msg::FilteredState m;
  m.stamp(stamp);
  m.x1(f.x1);
  m.x2(f.x2);
  m.p1(f.p1);
  m.p2(f.p2);
  return m;
}

control::FilteredState from_msg(const msg::FilteredState& m) {
  control::FilteredState f;
  f.seq = m.stamp().seq();
  f.t = m.stamp().sample_time_s();
  f.x1 = m.x1();
  f.x2 = m.x2();
  f.p1 = m.p1();
  f.p2 = m.p2();
  return f;
}

msg::ValveRequest to_msg(const control::ControlOutput& out, const control::ReferenceSample& ref,
                         msg::ControlLawId law, const msg::SampleStamp& stamp) {
  msg::ValveRequest m;
  m.stamp(stamp);
  m.law(static_cast<std::uint32_t>(law));
  m.u_ma(out.u_ma);
  m.u_unsaturated_ma(out.u_unsaturated_ma);
  m.xd(ref.xd);
  m.xd1(ref.xd1);
  const control::ControlTelemetry& t = out.telemetry;
  m.z1(t.z1);
  m.z2(t.z2);
  m.z3(t.z3);
  m.dhat(t.dhat);
  m.k3(t.k3);
  m.xb3dot_hat(t.xb3dot_hat);
  for (std::size_t i = 0; i < t.theta.size(); ++i) m.theta()[i] = t.theta[i];
  return m;
}

control::ControlOutput from_msg(const msg::ValveRequest& m) {
  control::ControlOutput out;
  out.u_ma = m.u_ma();
  out.u_unsaturated_ma = m.u_unsaturated_ma();
  control::ControlTelemetry& t = out.telemetry;
  t.z1 = m.z1();
  t.z2 = m.z2();
  t.z3 = m.z3();
  t.dhat = m.dhat();
  t.k3 = m.k3();
  t.xb3dot_hat = m.xb3dot_hat();
  for (std::size_t i = 0; i < t.theta.size(); ++i) t.theta[i] = m.theta()[i];
  return out;
}

msg::GroundTruth truth_msg(const plant::PlantState& truth, double load_force_n,
                           double load_mass_kg, double xb3_m_per_s2,
                           const msg::SampleStamp& stamp) {
  msg::GroundTruth m;
  m.stamp(stamp);
  m.load_force_n(load_force_n);
  m.disturbance_m_per_s2(-load_force_n / load_mass_kg);
  m.xb3_m_per_s2(xb3_m_per_s2);
  m.x1(truth.x1);
  m.x2(truth.x2);
  m.p1(truth.p1);
  m.p2(truth.p2);
  m.valve_opening_ma(truth.spool_ma);
  return m;
}

msg::ValveCommand make_command(double u_ma, double requested_u_ma, msg::CommandSource source,
                               const msg::SampleStamp& stamp) {
  msg::ValveCommand m;
  m.stamp(stamp);
  m.u_ma(u_ma);
  m.requested_u_ma(requested_u_ma);
  // Exact comparison on purpose: any change made by a limit counts.
  m.limited(is_request_source(source) && u_ma != requested_u_ma);
  m.source(static_cast<std::uint32_t>(source));
  return m;
}

bool is_finite(const msg::SensorSample& m) {
  return finite_stamp(m.stamp()) && std::isfinite(m.x1()) && std::isfinite(m.x2()) &&
         std::isfinite(m.p1()) && std::isfinite(m.p2());
}

bool is_finite(const msg::FilteredState& m) {
  return finite_stamp(m.stamp()) && std::isfinite(m.x1()) && std::isfinite(m.x2()) &&
         std::isfinite(m.p1()) && std::isfinite(m.p2());
}

bool is_finite(const msg::ValveRequest& m) {
  // Only what the supervisor acts on; telemetry may legitimately overflow in a
  // diverging law and is still worth recording.
  return finite_stamp(m.stamp()) && std::isfinite(m.u_ma());
}

bool is_finite(const msg::ValveCommand& m) {
  return finite_stamp(m.stamp()) && std::isfinite(m.u_ma());
}

std::optional<control::LawId> law_from_msg(std::uint32_t id) {
  if (const control::ControlLawEntry* e = control::find_law_id(id)) return e->id;
  return std::nullopt;
}

std::optional<msg::ControlLawId> law_id(std::string_view name) {
  if (const control::ControlLawEntry* e = control::find_law(name)) return to_msg(e->id);
  return std::nullopt;
}

std::string_view law_name(msg::ControlLawId id) {
  const control::ControlLawEntry* e = control::find_law_id(static_cast<std::uint32_t>(id));
  return e != nullptr ? e->name : "unknown";
}

}  // namespace ehs::services
