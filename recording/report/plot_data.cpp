#include "recording/report/plot_data.h"

#include <array>
#include <cstdio>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "common/number_text.h"
#include "recording/report/timing_report.h"

namespace ehs::recording::report {
namespace {
constexpr int kThetaCount = 9;  // [a1 a2 1 | a3 a4 a5 | a6 a7 a8]
constexpr double kMillimetresPerMetre = 1e3;


std::string optional_number(const std::optional<double>& v) { return v ? exact_number(*v) : ""; }

std::optional<double> at(const std::vector<double>& v, int i) {
  if (i < static_cast<int>(v.size())) return v[static_cast<std::size_t>(i)];
  return std::nullopt;
}
}  // namespace

std::size_t write_plot_series(const Recording& recording, std::ostream& out) {
  const auto truths = recording.all<msg::GroundTruth>();
  std::unordered_map<std::uint64_t, const msg::GroundTruth*> truth;
  std::unordered_map<std::uint64_t, double> measured_x1;
  std::unordered_map<std::uint64_t, double> applied_u;
  for (const auto& d : truths) truth.emplace(d.msg.stamp().seq(), &d.msg);
  for (const auto& d : recording.all<msg::SensorSample>()) {
    measured_x1.emplace(d.msg.stamp().seq(), d.msg.x1());
  }
  for (const auto& d : recording.all<msg::ValveCommand>()) {
    applied_u.emplace(d.msg.stamp().seq(), d.msg.u_ma());
  }
  out << "t,xd,x1,e_mm,u_ma,dhat,d_true";
  for (int i = 0; i < kThetaCount; ++i) out << ",theta_" << i;
  out << "\n";
  std::size_t rows = 0;
  std::unordered_set<std::uint64_t> seen;
  for (const auto& d : recording.all<msg::ValveRequest>()) {
    const msg::ValveRequest& q = d.msg;
    const std::uint64_t seq = q.stamp().seq();
    if (!seen.insert(seq).second) continue;
    std::optional<double> x1;
    std::optional<double> d_true;
    if (const auto it = truth.find(seq); it != truth.end()) {
      x1 = it->second->x1();
      d_true = it->second->disturbance_m_per_s2();
    } else if (const auto m = measured_x1.find(seq); m != measured_x1.end()) {
      x1 = m->second;
    }
    const auto u = applied_u.find(seq);
    std::optional<double> e_mm;
    if (x1) e_mm = (q.xd() - *x1) * kMillimetresPerMetre;
    out << exact_number(q.stamp().sample_time_s()) << ',' << exact_number(q.xd()) << ',' << optional_number(x1) << ','
        << optional_number(e_mm) << ',' << exact_number(u != applied_u.end() ? u->second : q.u_ma())
        << ',' << exact_number(q.dhat()) << ',' << optional_number(d_true);
    for (int i = 0; i < kThetaCount; ++i) out << ',' << exact_number(q.theta()[static_cast<std::size_t>(i)]);
    out << "\n";
    ++rows;
  }
  if (rows == 0) {
    throw std::runtime_error(recording.path + ": no valve-request records: nothing to plot");
  }
  return rows;
}

void write_parameter_table(const Recording& recording, std::ostream& out) {
  const ParameterSet& p = recording.parameters;
  out << "index,nominal,min,max,truth\n";
  for (int i = 0; i < kThetaCount; ++i) {
    out << i << ',' << optional_number(at(p.nominal, i)) << ',' << optional_number(at(p.min, i))
        << ',' << optional_number(at(p.max, i)) << ',' << optional_number(at(p.truth, i))
        << "\n";
  }
}

std::size_t write_loop_latencies(const Recording& recording, std::ostream& out) {
  const auto ages = publish_ages_us(recording, services::topics::kValveCommand);
  out << "latency_us\n";
  for (const double a : ages) out << exact_number(a) << "\n";
  return ages.size();
}

}  // namespace ehs::recording::report
