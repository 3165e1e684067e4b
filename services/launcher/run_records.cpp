#include "services/launcher/run_records.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>

#include "config/config_error.h"
#include "controller/reference_generator.h"

namespace ehs::services {

std::vector<run::LoopSample> join_records(const config::Scenario& scenario,
                                          const std::vector<PlantTraceRow>& plant,
                                          const std::vector<ControllerTraceRow>& controller) {
  const control::ReferenceGenerator reference(scenario.reference());
  std::map<std::uint64_t, const ControllerTraceRow*> by_k;
  for (const ControllerTraceRow& r : controller) by_k[r.k] = &r;
  std::vector<run::LoopSample> out;
  out.reserve(plant.size());
  for (const PlantTraceRow& p : plant) {
    run::LoopSample s;
    s.k = p.k;
    s.t = p.t;
    s.truth = p.truth;
    s.load_force_n = p.load_force_n;
    s.true_xb3 = p.true_xb3;
    s.sensor = p.sensor;
    s.u_applied_ma = p.u_applied_ma;
    const auto it = by_k.find(p.k);
    if (it != by_k.end()) {
      s.reference = it->second->reference;
      s.filtered = it->second->filtered;
      s.control = it->second->output;
    } else {
      s.reference = reference.at(p.t);  // the controller never saw this sample
    }
    out.push_back(s);
  }
  return out;
}

run::TrackingMetrics run_metrics(const config::Scenario& scenario,
                                 const std::vector<run::LoopSample>& samples) {
  const control::ReferenceGenerator reference(scenario.reference());
  run::TrackingMetricsAccumulator metrics(reference.fundamental_hz(), run::kDefaultSettleTimeS,
                                          scenario.supervisor().current_limit_ma());
  for (const run::LoopSample& s : samples) metrics.add(s.t, s.reference.xd, s.truth.x1, s.u_applied_ma);
  return metrics.result();
}

std::uint64_t rig_bytes_per_sample() {
  return sizeof(PlantTraceRow) + sizeof(ControllerTraceRow) + sizeof(run::LoopSample);
}

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

void check_run_fits_in_memory(const config::Scenario& scenario, const std::string& file,
                              std::uint64_t memory_bytes) {
  const double samples = std::ceil(scenario.duration_s() / scenario.sample_time_s());
  const double per_sample = static_cast<double>(rig_bytes_per_sample());
  if (samples * per_sample <= static_cast<double>(memory_bytes)) return;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  const double max_s =
      std::floor(static_cast<double>(memory_bytes) / per_sample) * scenario.sample_time_s();
  char text[256];
  std::snprintf(text, sizeof text,
                "%.6g s is %.6g samples; ehs-rig keeps %.0f bytes per sample in memory at the end "
                "of a run, more than this machine's %.3g GiB: at most %.6g s",
                scenario.duration_s(), samples, per_sample,
                static_cast<double>(memory_bytes) / kGiB, max_s);
  throw config::ConfigError(file, 0, "duration_s", text);
}

}  // namespace ehs::services
