#include "recording/record_convert.h"

#include <stdexcept>
#include <string>

namespace ehs::recording {

namespace {

// Sensor samples and filtered states share their layout (seq, t, x1, x2, p1,
// p2) in the core types and in the records.
template <class Rec, class State>
Rec state_record(const State& s, std::int64_t origin_time_ns, std::int64_t publish_time_ns) {
  Rec r;
  r.set_seq(s.seq);
  r.set_t(s.t);
  r.set_origin_time_ns(origin_time_ns);
  r.set_publish_time_ns(publish_time_ns);
  r.set_x1(s.x1);
  r.set_x2(s.x2);
  r.set_p1(s.p1);
  r.set_p2(s.p2);
  return r;
}

template <class State, class Rec>
State state_of(const Rec& r) {
  State s;
  s.seq = r.seq();
  s.t = r.t();
  s.x1 = r.x1();
  s.x2 = r.x2();
  s.p1 = r.p1();
  s.p2 = r.p2();
  return s;
}

// One Record holding a copy of r in the oneof field `mutable_field` returns.
template <class Rec>
Record wrap(const Rec& r, Rec* (Record::*mutable_field)()) {
  Record rec;
  *(rec.*mutable_field)() = r;
  return rec;
}

}  // namespace

SensorSample to_record(const plant::SensorSample& s, std::int64_t origin_time_ns,
                       std::int64_t publish_time_ns) {
  return state_record<SensorSample>(s, origin_time_ns, publish_time_ns);
}

plant::SensorSample from_record(const SensorSample& r) { return state_of<plant::SensorSample>(r); }

FilteredState to_record(const control::FilteredState& s, std::int64_t origin_time_ns,
                        std::int64_t publish_time_ns) {
  return state_record<FilteredState>(s, origin_time_ns, publish_time_ns);
}

control::FilteredState from_record(const FilteredState& r) {
  return state_of<control::FilteredState>(r);
}

ValveRequest to_record(std::uint64_t seq, double t, std::int64_t origin_time_ns,
                       std::int64_t publish_time_ns, std::string_view law,
                       const control::ReferenceSample& reference,
                       const control::ControlOutput& output) {
  ValveRequest r;
  r.set_seq(seq);
  r.set_t(t);
  r.set_origin_time_ns(origin_time_ns);
  r.set_publish_time_ns(publish_time_ns);
  r.set_law(std::string(law));
  r.set_u_ma(output.u_ma);
  r.set_u_unsaturated_ma(output.u_unsaturated_ma);
  r.set_xd(reference.xd);
  r.set_xd1(reference.xd1);
  r.set_xd2(reference.xd2);
  r.set_xd3(reference.xd3);
  const control::ControlTelemetry& tm = output.telemetry;
  r.set_z1(tm.z1);
  r.set_z2(tm.z2);
  r.set_z3(tm.z3);
  r.set_dhat(tm.dhat);
  r.set_k3(tm.k3);
  r.set_xb3dot_hat(tm.xb3dot_hat);
  for (const double a : tm.theta) r.add_theta(a);
  return r;
}

control::ReferenceSample reference_of(const ValveRequest& r) {
  control::ReferenceSample ref;
  ref.xd = r.xd();
  ref.xd1 = r.xd1();
  ref.xd2 = r.xd2();
  ref.xd3 = r.xd3();
  return ref;
}

control::ControlOutput control_output_of(const ValveRequest& r) {
  control::ControlOutput out;
  out.u_ma = r.u_ma();
  out.u_unsaturated_ma = r.u_unsaturated_ma();
  control::ControlTelemetry& tm = out.telemetry;
  tm.z1 = r.z1();
  tm.z2 = r.z2();
  tm.z3 = r.z3();
  tm.dhat = r.dhat();
  tm.k3 = r.k3();
  tm.xb3dot_hat = r.xb3dot_hat();
  const auto n = static_cast<std::size_t>(r.theta_size());
  if (n != 0 && n != tm.theta.size()) {
    throw std::invalid_argument("valve request seq " + std::to_string(r.seq()) + ": theta has " +
                                std::to_string(n) + " entries, expected " +
                                std::to_string(tm.theta.size()));
  }
  for (std::size_t i = 0; i < n; ++i) tm.theta[i] = r.theta(static_cast<int>(i));
  return out;
}

Record make_record(const SensorSample& r) { return wrap(r, &Record::mutable_sensor); }
Record make_record(const FilteredState& r) { return wrap(r, &Record::mutable_filtered); }
Record make_record(const ValveRequest& r) { return wrap(r, &Record::mutable_request); }
Record make_record(const ValveCommand& r) { return wrap(r, &Record::mutable_command); }
Record make_record(const ModeCommand& r) { return wrap(r, &Record::mutable_mode_command); }
Record make_record(const ModeAck& r) { return wrap(r, &Record::mutable_mode_ack); }
Record make_record(const SupervisorStatus& r) { return wrap(r, &Record::mutable_status); }
Record make_record(const TimingStats& r) { return wrap(r, &Record::mutable_timing); }
Record make_record(const ServiceState& r) { return wrap(r, &Record::mutable_service_state); }
Record make_record(const GroundTruth& r) { return wrap(r, &Record::mutable_truth); }

}  // namespace ehs::recording
