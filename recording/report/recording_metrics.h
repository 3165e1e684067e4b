#pragma once
// The paper's Table 1 metrics (M, mu, phi, plus max |u| and saturation) from a
// recording, computed by the same accumulator ehs-sim uses in the run
// (run/tracking_metrics.h), on the same samples in the same order, so the two
// agree to the last bit for an ehs-sim recording.
//
// Per valve request (in file order, each seq once): xd from the request; x1
// from the ground truth of that seq (ehs-sim, a simulated rig plant) or else
// the sensor sample (a real rig knows only the measurement); u from the valve
// command (what was applied) or else the request.

#include <cstdint>

#include "recording/run_recording.h"
#include "run/loop_sample.h"
#include "run/tracking_metrics.h"

namespace ehs::recording::report {

struct MetricsOptions {
  // Start of the "after the transient" window, as ehs-sim's default.
  double settle_time_s = run::kDefaultSettleTimeS;
};

struct RecordingMetrics {
  run::TrackingMetrics metrics;
  bool true_position = false;    // x1 from ground truth for every sample used
  bool applied_current = false;  // u from valve commands for every sample used
  std::uint64_t skipped_no_position = 0;  // requests with no truth or sensor record
  std::uint64_t skipped_duplicates = 0;   // repeated seq (lockstep re-sends)
  // Names of the metrics that are NaN or infinite ("M", "mu", "phi", ...):
  // non-finite samples in the file. phi of a non-periodic reference is NaN
  // by definition and not listed.
  std::string non_finite;
};

// Throws std::runtime_error naming the file when it holds no valve request
// with a position to compare against.
RecordingMetrics tracking_metrics(const Recording& recording, const MetricsOptions& options = {});

}  // namespace ehs::recording::report
