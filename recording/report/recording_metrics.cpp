#include "recording/report/recording_metrics.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <unordered_map>
#include <unordered_set>

#include "controller/reference_generator.h"

namespace ehs::recording::report {

RecordingMetrics tracking_metrics(const Recording& recording, const MetricsOptions& options) {
  std::unordered_map<std::uint64_t, double> true_x1;
  std::unordered_map<std::uint64_t, double> measured_x1;
  std::unordered_map<std::uint64_t, double> applied_u;
  for (const auto& d : recording.all<msg::GroundTruth>()) {
    true_x1.emplace(d.msg.stamp().seq(), d.msg.x1());
  }
  for (const auto& d : recording.all<msg::SensorSample>()) {
    measured_x1.emplace(d.msg.stamp().seq(), d.msg.x1());
  }
  for (const auto& d : recording.all<msg::ValveCommand>()) {
    applied_u.emplace(d.msg.stamp().seq(), d.msg.u_ma());
  }
  const auto requests = recording.all<msg::ValveRequest>();
  if (requests.empty()) {
    throw std::runtime_error(recording.path +
                             ": no valve-request records, so no reference to measure the "
                             "tracking against");
  }

  const config::Scenario& scenario = recording.required_scenario();
  const control::ReferenceGenerator reference(scenario.reference());
  run::TrackingMetricsAccumulator acc(reference.fundamental_hz(), options.settle_time_s,
                                      scenario.supervisor().current_limit_ma());
  RecordingMetrics out;
  out.true_position = true;
  out.applied_current = true;
  std::unordered_set<std::uint64_t> seen;
  for (const auto& d : requests) {
    const msg::ValveRequest& q = d.msg;
    const std::uint64_t seq = q.stamp().seq();
    if (!seen.insert(seq).second) {
      ++out.skipped_duplicates;
      continue;
    }
    double x1 = 0.0;
    if (const auto it = true_x1.find(seq); it != true_x1.end()) {
      x1 = it->second;
    } else if (const auto m = measured_x1.find(seq); m != measured_x1.end()) {
      x1 = m->second;
      out.true_position = false;
    } else {
      ++out.skipped_no_position;
      continue;
    }
    double u = q.u_ma();
    if (const auto it = applied_u.find(seq); it != applied_u.end()) {
      u = it->second;
    } else {
      out.applied_current = false;
    }
    acc.add(q.stamp().sample_time_s(), q.xd(), x1, u);
  }
  out.metrics = acc.result();
  const run::TrackingMetrics& m = out.metrics;
  const std::pair<const char*, double> named[] = {
      {"M", m.max_error_mm},          {"mu", m.mean_error_mm},
      {"M after settle", m.max_error_after_settle_mm}, {"max|u|", m.max_abs_u_ma},
      {"phi", reference.fundamental_hz() > 0 ? m.phase_lag_deg : 0.0}};
  for (const auto& [name, v] : named) {
    if (!std::isfinite(v)) out.non_finite += (out.non_finite.empty() ? "" : ", ") + std::string(name);
  }
  if (out.metrics.samples == 0) {
    throw std::runtime_error(recording.path +
                             ": no valve request has a sensor or ground-truth record of the same "
                             "sample, so there is no position to compare with the reference");
  }
  return out;
}

}  // namespace ehs::recording::report
