#pragma once
// Timing of a recorded run: the services' own per-hop statistics (the newest
// TimingStats of each service and input topic) and the age of every loop
// loop message at publication, publish_time_ns - origin_time_ns, i.e. the latency
// from the plant's sensor sample to each hop (to the valve command: the loop
// latency). ehs-sim recordings carry no stamps and have neither.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "recording/run_recording.h"

namespace ehs::recording::report {

struct LatencySummary {
  std::string topic;  // "ehs/sensor_sample", ... "ehs/valve_command"
  std::uint64_t samples = 0;
  double p50_us = 0.0;
  double p90_us = 0.0;
  double p99_us = 0.0;
  double p999_us = 0.0;
  double max_us = 0.0;
};

// Nearest-rank percentile (q in [0, 1]) of `sorted`, which must not be empty.
double percentile(const std::vector<double>& sorted, double q);

// Ages at publication of the messages of a loop topic that carry both stamps, us.
std::vector<double> publish_ages_us(const Recording& recording, std::string_view loop_topic);

// One summary per loop kind that has stamped records.
std::vector<LatencySummary> hop_latencies(const Recording& recording);

// The newest statistics of each (service, topic), in order of first appearance.
std::vector<msg::TimingStats> latest_timing(const Recording& recording);

// Both tables, or a line saying the recording has no timing data.
void print_timing(std::ostream& out, const Recording& recording);

}  // namespace ehs::recording::report
