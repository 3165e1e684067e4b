#pragma once
// Records an in-process ehs-sim run in the rig's recording format: per sample
// the sensor, filtered, request, command and ground-truth records, exactly the
// values the loop used, so a report computed from the file equals the one
// computed in the run.

#include <cstdint>
#include <string>
#include <string_view>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_recording.pb.h"
#include "recording/record_writer.h"
#include "run/loop_sample.h"

namespace ehs::recording {

// What the caller knows about the run and the library must not look up itself.
struct SimRunInfo {
  std::string software_version;
  std::int64_t start_time_unix_ns = 0;  // wall clock, read by the caller
  std::string gains_preset;
  std::string label;                    // for legends; empty = "<law> <scenario name>"
};

// The nine parameters of the law (model doc eq. 4): nominal from the
// controller's model, the projection box from its gains (drc, narc; none for
// pid) and the truth from the true plant.
ParameterSet parameter_set(const config::Scenario& scenario, std::string_view law);

// Header with source EHS_SIM, clock IN_PROCESS, the full scenario, the law and
// parameter_set(). Throws std::invalid_argument for an unknown law name.
Header sim_header(const config::Scenario& scenario, std::string_view law, const SimRunInfo& info);

class SimRecorder {
 public:
  // `writer` must outlive the recorder.
  SimRecorder(RecordWriter& writer, const config::Scenario& scenario, std::string law);

  // Writes the five records of one loop sample.
  void record(const run::LoopSample& s);

  // For sim::RunOptions::on_sample (ehs-sim).
  run::SampleCallback callback();

 private:
  RecordWriter& writer_;
  std::string law_;
  double load_mass_kg_;
};

}  // namespace ehs::recording
