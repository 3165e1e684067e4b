#pragma once
// Everything one service knows about the timing of one input topic: arrival
// verdicts (timing_classifier.h), age percentiles (latency_histogram.h), its
// own watchdog (arrival_watchdog.h) and the DDS signals (deadline missed,
// liveliness lost), reported as a msg::TimingStats. Not thread-safe: the
// owning node serialises calls.

#include <cstdint>
#include <string>

#include "idl/ehs_topics.h"
#include "services/timing/arrival_watchdog.h"
#include "services/timing/latency_histogram.h"
#include "services/timing/timing_classifier.h"

namespace ehs::services {

class TopicMonitor {
 public:
  TopicMonitor(std::string topic, TimingThresholds thresholds, std::int64_t watchdog_period_ns);

  Arrival on_sample(const msg::SampleStamp& stamp, std::int64_t receive_ns);
  void on_deadline_missed(std::uint64_t total_count) { deadline_misses_ = total_count; }
  void on_liveliness_lost() { ++liveliness_lost_; }
  void add_overruns(std::uint64_t n) { overruns_ += n; }
  // A sample with NaN/Inf where the service acts on it: rejected, treated as missing.
  void on_rejected() { ++rejected_; }

  const std::string& topic() const { return topic_; }
  const TimingClassifier& classifier() const { return classifier_; }
  const ArrivalWatchdog& watchdog() const { return watchdog_; }
  const LatencyHistogram& ages() const { return ages_; }

  msg::TimingStats report(const std::string& service, std::int64_t now_ns, bool final_report) const;

 private:
  std::string topic_;
  TimingClassifier classifier_;
  ArrivalWatchdog watchdog_;
  LatencyHistogram ages_;
  std::uint64_t deadline_misses_ = 0;
  std::uint64_t liveliness_lost_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t rejected_ = 0;
};

// One line for logs: "ehs/valve_command: 10000 received, 9990 on time, ...".
std::string describe(const msg::TimingStats& s);

}  // namespace ehs::services
