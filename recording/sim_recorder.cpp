#include "recording/sim_recorder.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "controller/control_law_factory.h"
#include "controller/model_coefficients.h"
#include "controller/parameter_projection.h"
#include "recording/record_convert.h"

namespace ehs::recording {
namespace {

void add(const control::Vec3& v, google::protobuf::RepeatedField<double>* out) {
  for (const double a : v) out->Add(a);
}

}  // namespace

ParameterSet parameter_set(const config::Scenario& scenario, std::string_view law) {
  const control::ControlLawEntry& entry = control::law_entry(control::parse_law(law));
  ParameterSet p;
  const auto nominal = control::ModelCoefficients::from(scenario.controller().nominal_model());
  const auto truth = control::ModelCoefficients::from(scenario.plant());
  for (const auto* v : {&nominal.ag, &nominal.ah1, &nominal.ah2}) add(*v, p.mutable_nominal());
  for (const auto* v : {&truth.ag, &truth.ah1, &truth.ah2}) add(*v, p.mutable_truth());
  if (entry.robust_gains != nullptr) {
    const config::RobustGains* gains = entry.robust_gains(scenario.controller());
    // The same boxes AdaptiveRobustController projects onto.
    const double f = gains->parameter_bound_fraction();
    for (const auto* v : {&nominal.ag, &nominal.ah1, &nominal.ah2}) {
      const auto box = control::ParameterBox::around(*v, f);
      add(box.lower, p.mutable_min());
      add(box.upper, p.mutable_max());
    }
  }
  return p;
}

Header sim_header(const config::Scenario& scenario, std::string_view law, const SimRunInfo& info) {
  Header h;
  h.set_software_version(info.software_version);
  h.set_start_time_unix_ns(info.start_time_unix_ns);
  h.set_source(EHS_SIM);
  h.set_clock(IN_PROCESS);
  *h.mutable_scenario() = scenario;
  h.set_controller(std::string(law));
  h.set_gains_preset(info.gains_preset);
  h.set_label(info.label.empty() ? std::string(law) + " " + scenario.name() : info.label);
  *h.mutable_parameters() = parameter_set(scenario, law);
  return h;
}

SimRecorder::SimRecorder(RecordWriter& writer, const config::Scenario& scenario, std::string law)
    : writer_(writer),
      law_(std::move(law)),
      load_mass_kg_(scenario.plant().load_mass_kg()) {
  control::parse_law(law_);  // throws std::invalid_argument for an unknown law
}

void SimRecorder::record(const run::LoopSample& s) {
  // ehs-sim publishes nothing: origin and publish times are 0.
  writer_.write(make_record(to_record(s.sensor, 0, 0)));
  writer_.write(make_record(to_record(s.filtered, 0, 0)));
  writer_.write(make_record(to_record(s.k, s.t, 0, 0, law_, s.reference, s.control)));

  ValveCommand c;
  c.set_seq(s.k);
  c.set_t(s.t);
  c.set_origin_time_ns(0);
  c.set_publish_time_ns(0);
  c.set_u_ma(s.u_applied_ma);
  c.set_requested_u_ma(s.control.u_ma);
  c.set_limited(s.u_applied_ma != s.control.u_ma);
  c.set_safe_state(false);
  c.set_mode(MODE_RUNNING);  // the in-process loop has no supervisor modes
  writer_.write(make_record(c));

  GroundTruth g;
  g.set_seq(s.k);
  g.set_t(s.t);
  g.set_load_force_n(s.load_force_n);
  g.set_disturbance_m_per_s2(-s.load_force_n / load_mass_kg_);  // d = -fL/m (model doc eq. 4)
  g.set_xb3_m_per_s2(s.true_xb3);
  g.set_x1(s.truth.x1);
  g.set_x2(s.truth.x2);
  g.set_p1(s.truth.p1);
  g.set_p2(s.truth.p2);
  g.set_valve_opening_ma(s.truth.spool_ma);
  writer_.write(make_record(g));
}

run::SampleCallback SimRecorder::callback() {
  return [this](const run::LoopSample& s) { record(s); };
}

}  // namespace ehs::recording
