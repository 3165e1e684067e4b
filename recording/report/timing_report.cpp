#include "recording/report/timing_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <utility>

#include "recording/record_kind.h"

namespace ehs::recording::report {
namespace {
constexpr double kNsPerUs = 1e3;
constexpr double kP50 = 0.5, kP90 = 0.9, kP99 = 0.99, kP999 = 0.999;
constexpr std::array<Record::KindCase, 4> kLoopKinds = {Record::kSensor, Record::kFiltered,
                                                        Record::kRequest, Record::kCommand};

template <typename Message>
bool stamps(const Message& m, std::int64_t* origin, std::int64_t* publish) {
  *origin = m.origin_time_ns();
  *publish = m.publish_time_ns();
  return m.origin_time_ns() != 0 && m.publish_time_ns() != 0;
}
}  // namespace

double percentile(const std::vector<double>& sorted, double q) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n)));
  return sorted[std::min(rank, sorted.size()) - 1];
}

std::vector<double> publish_ages_us(const Recording& recording, Record::KindCase kind) {
  std::vector<double> ages;
  for (const Record& r : recording.records) {
    if (r.kind_case() != kind) continue;
    std::int64_t origin = 0;
    std::int64_t publish = 0;
    bool ok = false;
    switch (kind) {
      case Record::kSensor: ok = stamps(r.sensor(), &origin, &publish); break;
      case Record::kFiltered: ok = stamps(r.filtered(), &origin, &publish); break;
      case Record::kRequest: ok = stamps(r.request(), &origin, &publish); break;
      case Record::kCommand: ok = stamps(r.command(), &origin, &publish); break;
      default: break;
    }
    if (ok) ages.push_back(static_cast<double>(publish - origin) / kNsPerUs);
  }
  return ages;
}

std::vector<LatencySummary> hop_latencies(const Recording& recording) {
  std::vector<LatencySummary> out;
  for (const Record::KindCase kind : kLoopKinds) {
    std::vector<double> ages = publish_ages_us(recording, kind);
    if (ages.empty()) continue;
    std::sort(ages.begin(), ages.end());
    LatencySummary s;
    s.kind = std::string(kind_name(kind));
    s.samples = ages.size();
    s.p50_us = percentile(ages, kP50);
    s.p90_us = percentile(ages, kP90);
    s.p99_us = percentile(ages, kP99);
    s.p999_us = percentile(ages, kP999);
    s.max_us = ages.back();
    out.push_back(s);
  }
  return out;
}

std::vector<TimingStats> latest_timing(const Recording& recording) {
  std::vector<TimingStats> out;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  for (const Record& r : recording.records) {
    if (!r.has_timing()) continue;
    const TimingStats& s = r.timing();
    const auto key = std::make_pair(s.service(), s.topic());
    const auto it = index.find(key);
    if (it == index.end()) {
      index.emplace(key, out.size());
      out.push_back(s);
    } else {
      out[it->second] = s;  // counts are cumulative: the newest is the total
    }
  }
  return out;
}

void print_timing(std::ostream& out, const Recording& recording) {
  const auto stats = latest_timing(recording);
  const auto hops = hop_latencies(recording);
  if (stats.empty() && hops.empty()) {
    out << recording.path
        << ": no timing data (an ehs-sim recording has neither timing statistics nor "
           "publish stamps)\n";
    return;
  }
  if (!stats.empty()) {
    out << "Per hop, as the services counted (newest report of each):\n";
    std::array<char, 256> line{};
    std::snprintf(line.data(), line.size(), "%-16s %-22s %9s %9s %7s %8s %7s %6s %9s %9s %9s %9s\n",
                  "service", "topic", "received", "on time", "late", "too late", "lost", "dup",
                  "p50 us", "p99 us", "p99.9 us", "max us");
    out << line.data();
    for (const TimingStats& s : stats) {
      std::snprintf(line.data(), line.size(),
                    "%-16s %-22s %9llu %9llu %7llu %8llu %7llu %6llu %9.1f %9.1f %9.1f %9.1f%s\n",
                    s.service().c_str(), s.topic().c_str(),
                    static_cast<unsigned long long>(s.received()),
                    static_cast<unsigned long long>(s.on_time()),
                    static_cast<unsigned long long>(s.late()),
                    static_cast<unsigned long long>(s.too_late()),
                    static_cast<unsigned long long>(s.lost()),
                    static_cast<unsigned long long>(s.duplicate()), s.latency_p50_us(),
                    s.latency_p99_us(), s.latency_p999_us(), s.latency_max_us(),
                    s.final_report() ? "" : "  (not final)");
      out << line.data();
    }
  }
  if (!hops.empty()) {
    out << "Age at publication since the sensor sample (from the record stamps):\n";
    std::array<char, 160> line{};
    std::snprintf(line.data(), line.size(), "%-10s %9s %9s %9s %9s %9s %9s\n", "topic", "samples",
                  "p50 us", "p90 us", "p99 us", "p99.9 us", "max us");
    out << line.data();
    for (const LatencySummary& h : hops) {
      std::snprintf(line.data(), line.size(), "%-10s %9llu %9.1f %9.1f %9.1f %9.1f %9.1f\n",
                    h.kind.c_str(), static_cast<unsigned long long>(h.samples), h.p50_us,
                    h.p90_us, h.p99_us, h.p999_us, h.max_us);
      out << line.data();
    }
    out << "(command: the loop latency, from the sensor sample to the valve command)\n";
  }
}

}  // namespace ehs::recording::report
