#include "recording/sim_recorder.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "controller/control_law_factory.h"
#include "controller/model_coefficients.h"
#include "controller/parameter_projection.h"
#include "services/topics/conversions.h"

namespace ehs::recording {
namespace {

constexpr double kNsPerS = 1e9;

void add(const control::Vec3& v, std::vector<double>* out) {
  for (const double a : v) out->push_back(a);
}

}  // namespace

ParameterSet parameter_set(const config::Scenario& scenario, std::string_view law) {
  const control::ControlLawEntry& entry = control::law_entry(control::parse_law(law));
  ParameterSet p;
  const auto nominal = control::ModelCoefficients::from(scenario.controller().nominal_model());
  const auto truth = control::ModelCoefficients::from(scenario.plant());
  for (const auto* v : {&nominal.ag, &nominal.ah1, &nominal.ah2}) add(*v, &p.nominal);
  for (const auto* v : {&truth.ag, &truth.ah1, &truth.ah2}) add(*v, &p.truth);
  if (entry.robust_gains != nullptr) {
    const config::RobustGains* gains = entry.robust_gains(scenario.controller());
    // The same boxes AdaptiveRobustController projects onto.
    const double f = gains->parameter_bound_fraction();
    for (const auto* v : {&nominal.ag, &nominal.ah1, &nominal.ah2}) {
      const auto box = control::ParameterBox::around(*v, f);
      add(box.lower, &p.min);
      add(box.upper, &p.max);
    }
  }
  return p;
}

RunInfo sim_run_info(const config::Scenario& scenario, std::string_view law,
                     const SimRunInfo& info) {
  control::parse_law(law);  // throws std::invalid_argument for an unknown law
  RunInfo r;
  r.software_version = info.software_version;
  r.start_time_unix_ns = info.start_time_unix_ns;
  r.source = kSourceSim;
  r.clock = kClockInProcess;
  r.controller = std::string(law);
  r.gains_preset = info.gains_preset;
  r.scenario = scenario.name();
  r.label = info.label.empty() ? std::string(law) + " " + scenario.name() : info.label;
  return r;
}

std::vector<ConfigFile> scenario_files(const config::Scenario& scenario) {
  std::string all;
  std::string gains;
  google::protobuf::TextFormat::PrintToString(scenario, &all);
  google::protobuf::TextFormat::PrintToString(scenario.controller(), &gains);
  return {{kScenarioAttachment, all}, {kGainsAttachment, gains}};
}

SimRecorder::SimRecorder(RunWriter& writer, const config::Scenario& scenario, std::string law)
    : writer_(writer),
      law_(std::move(law)),
      load_mass_kg_(scenario.plant().load_mass_kg()) {
  control::parse_law(law_);  // throws std::invalid_argument for an unknown law
}

void SimRecorder::record(const run::LoopSample& s) {
  // The sample time is the log time; nothing is published (times 0).
  const auto log_ns = static_cast<std::uint64_t>(std::llround(s.t * kNsPerS));
  const msg::SensorSample sensor = services::to_msg(s.sensor, 0);
  const msg::SampleStamp& stamp = sensor.stamp();
  writer_.write(sensor, log_ns);
  writer_.write(services::to_msg(s.filtered, stamp), log_ns);
  writer_.write(services::to_msg(s.control, s.reference, *services::law_id(law_), stamp), log_ns);
  writer_.write(services::make_command(s.u_applied_ma, s.control.u_ma, msg::COMMAND_FROM_REQUEST,
                                       stamp),
                log_ns);
  writer_.write(services::truth_msg(s.truth, s.load_force_n, load_mass_kg_, s.true_xb3, stamp),
                log_ns);
}

run::SampleCallback SimRecorder::callback() {
  return [this](const run::LoopSample& s) { record(s); };
}

}  // namespace ehs::recording
