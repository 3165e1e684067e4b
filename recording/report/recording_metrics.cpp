#include "recording/report/recording_metrics.h"

#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "controller/reference_generator.h"

namespace ehs::recording::report {

RecordingMetrics tracking_metrics(const Recording& recording, const MetricsOptions& options) {
  std::unordered_map<std::uint64_t, double> true_x1;
  std::unordered_map<std::uint64_t, double> measured_x1;
  std::unordered_map<std::uint64_t, double> applied_u;
  std::size_t requests = 0;
  for (const Record& r : recording.records) {
    if (r.has_truth()) true_x1.emplace(r.truth().seq(), r.truth().x1());
    if (r.has_sensor()) measured_x1.emplace(r.sensor().seq(), r.sensor().x1());
    if (r.has_command()) applied_u.emplace(r.command().seq(), r.command().u_ma());
    if (r.has_request()) ++requests;
  }
  if (requests == 0) {
    throw std::runtime_error(recording.path +
                             ": no valve-request records, so no reference to measure the "
                             "tracking against");
  }

  const config::Scenario& scenario = recording.header.scenario();
  const control::ReferenceGenerator reference(scenario.reference());
  run::TrackingMetricsAccumulator acc(reference.fundamental_hz(), options.settle_time_s,
                                      scenario.controller().current_limit_ma());
  RecordingMetrics out;
  out.true_position = true;
  out.applied_current = true;
  std::unordered_set<std::uint64_t> seen;
  for (const Record& r : recording.records) {
    if (!r.has_request()) continue;
    const ValveRequest& q = r.request();
    if (!seen.insert(q.seq()).second) {
      ++out.skipped_duplicates;
      continue;
    }
    double x1 = 0.0;
    if (const auto it = true_x1.find(q.seq()); it != true_x1.end()) {
      x1 = it->second;
    } else if (const auto m = measured_x1.find(q.seq()); m != measured_x1.end()) {
      x1 = m->second;
      out.true_position = false;
    } else {
      ++out.skipped_no_position;
      continue;
    }
    double u = q.u_ma();
    if (const auto it = applied_u.find(q.seq()); it != applied_u.end()) {
      u = it->second;
    } else {
      out.applied_current = false;
    }
    acc.add(q.t(), q.xd(), x1, u);
  }
  out.metrics = acc.result();
  if (out.metrics.samples == 0) {
    throw std::runtime_error(recording.path +
                             ": no valve request has a sensor or ground-truth record of the same "
                             "sample, so there is no position to compare with the reference");
  }
  return out;
}

}  // namespace ehs::recording::report
