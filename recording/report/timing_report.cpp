#include "recording/report/timing_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <utility>

#include <stdexcept>

#include "services/topics/topic_names.h"

namespace ehs::recording::report {
namespace {
constexpr double kNsPerUs = 1e3;
constexpr double kP50 = 0.5, kP90 = 0.9, kP99 = 0.99, kP999 = 0.999;
constexpr std::array<std::string_view, 4> kLoopTopics = {
    services::topics::kSensorSample, services::topics::kFilteredState,
    services::topics::kValveRequest, services::topics::kValveCommand};

template <class M>
std::vector<double> ages_of(const Recording& recording) {
  std::vector<double> ages;
  for (const auto& d : recording.all<M>()) {
    const msg::SampleStamp& s = d.msg.stamp();
    if (s.origin_time_ns() != 0 && s.publish_time_ns() != 0) {
      ages.push_back(static_cast<double>(s.publish_time_ns() - s.origin_time_ns()) / kNsPerUs);
    }
  }
  return ages;
}
}  // namespace

double percentile(const std::vector<double>& sorted, double q) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n)));
  return sorted[std::min(rank, sorted.size()) - 1];
}

std::vector<double> publish_ages_us(const Recording& recording, std::string_view loop_topic) {
  namespace t = services::topics;
  if (loop_topic == t::kSensorSample) return ages_of<msg::SensorSample>(recording);
  if (loop_topic == t::kFilteredState) return ages_of<msg::FilteredState>(recording);
  if (loop_topic == t::kValveRequest) return ages_of<msg::ValveRequest>(recording);
  if (loop_topic == t::kValveCommand) return ages_of<msg::ValveCommand>(recording);
  throw std::invalid_argument("'" + std::string(loop_topic) + "' is not a loop topic");
}

std::vector<LatencySummary> hop_latencies(const Recording& recording) {
  std::vector<LatencySummary> out;
  for (const std::string_view topic : kLoopTopics) {
    std::vector<double> ages = publish_ages_us(recording, topic);
    if (ages.empty()) continue;
    std::sort(ages.begin(), ages.end());
    LatencySummary s;
    s.topic = std::string(topic);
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

std::vector<msg::TimingStats> latest_timing(const Recording& recording) {
  std::vector<msg::TimingStats> out;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  for (const auto& d : recording.all<msg::TimingStats>()) {
    const msg::TimingStats& s = d.msg;
    const auto key = std::make_pair(s.service().to_string(), s.topic().to_string());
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
    for (const msg::TimingStats& s : stats) {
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
    std::snprintf(line.data(), line.size(), "%-20s %9s %9s %9s %9s %9s %9s\n", "topic", "samples",
                  "p50 us", "p90 us", "p99 us", "p99.9 us", "max us");
    out << line.data();
    for (const LatencySummary& h : hops) {
      std::snprintf(line.data(), line.size(), "%-20s %9llu %9.1f %9.1f %9.1f %9.1f %9.1f\n",
                    h.topic.c_str(), static_cast<unsigned long long>(h.samples), h.p50_us,
                    h.p90_us, h.p99_us, h.p999_us, h.max_us);
      out << line.data();
    }
    out << "(ehs/valve_command: the loop latency, from the sensor sample to the valve command)\n";
  }
}

}  // namespace ehs::recording::report
