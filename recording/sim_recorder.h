#pragma once
// Records an in-process ehs-sim run as the rig's recorder would record the
// rig: per loop sample the sensor, filtered, request, command and
// ground-truth messages, built by the rig's own conversions
// (services/topics/conversions.h) and written as their CDR bytes, so a report
// computed from the file equals the one computed in the run. Publish and
// origin times are 0 (nothing is published); log time is the sample time.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "idl/ehs_config.pb.h"
#include "recording/run_writer.h"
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
// pid) and the truth from the true plant. Throws std::invalid_argument for an
// unknown law name.
ParameterSet parameter_set(const config::Scenario& scenario, std::string_view law);

// Run metadata of an ehs-sim run: source ehs-sim, clock in-process.
RunInfo sim_run_info(const config::Scenario& scenario, std::string_view law,
                     const SimRunInfo& info);

// The attachments of a run: the complete scenario and its controller gains
// as Protobuf text (what ran, --gains and --override applied).
std::vector<ConfigFile> scenario_files(const config::Scenario& scenario);

class SimRecorder {
 public:
  // `writer` must outlive the recorder. Throws std::invalid_argument for an
  // unknown law name.
  SimRecorder(RunWriter& writer, const config::Scenario& scenario, std::string law);

  // Writes the five messages of one loop sample.
  void record(const run::LoopSample& s);

  // For sim::RunOptions::on_sample (ehs-sim).
  run::SampleCallback callback();

 private:
  RunWriter& writer_;
  std::string law_;
  double load_mass_kg_;
};

}  // namespace ehs::recording
