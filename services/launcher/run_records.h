#pragma once
// What a rig run leaves behind, joined into what ehs-sim produces: the
// plant's and the controller's run records (services/app/trace_files.h) as
// one run::LoopSample per plant sample, and the tracking metrics over them.

#include <cstdint>
#include <string>
#include <vector>

#include "idl/ehs_config.pb.h"
#include "services/app/trace_files.h"
#include "run/loop_sample.h"
#include "run/tracking_metrics.h"

namespace ehs::services {

// One sample per plant row; a sample the controller never saw gets the
// scenario's reference at its time and no control output.
std::vector<run::LoopSample> join_records(const config::Scenario& scenario,
                                          const std::vector<PlantTraceRow>& plant,
                                          const std::vector<ControllerTraceRow>& controller);

// The metrics ehs-sim computes, over the applied valve current.
run::TrackingMetrics run_metrics(const config::Scenario& scenario,
                                 const std::vector<run::LoopSample>& samples);

// Bytes ehs-rig holds per plant sample when a run ends: both run records
// read back and the joined samples are in memory at once.
std::uint64_t rig_bytes_per_sample();
// This machine's physical memory, bytes.
std::uint64_t physical_memory_bytes();
// Refuses a scenario whose samples would not fit in memory_bytes when the
// run ends (config::ConfigError on `file`, field duration_s, naming the
// number of samples and the longest duration that fits), before any
// process starts: not a std::bad_alloc after the whole run.
void check_run_fits_in_memory(const config::Scenario& scenario, const std::string& file,
                              std::uint64_t memory_bytes);

}  // namespace ehs::services
