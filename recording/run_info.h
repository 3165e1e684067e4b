#pragma once
// What a recording says about its run, beside the messages: the run metadata
// (one MCAP metadata record, "ehs_run"), the nine estimated parameters with
// their bounds ("ehs_parameters", for Figure 8) and the configuration text
// files the run used (MCAP attachments).

#include <cstdint>
#include <string>
#include <vector>

#include "recording/mcap/mcap_format.h"
#include "run/program_names.h"

namespace ehs::recording {

inline constexpr const char* kRunMetadata = "ehs_run";
inline constexpr const char* kParametersMetadata = "ehs_parameters";
inline constexpr const char* kSourceSim = run::kProgramSim;
inline constexpr const char* kSourceRig = run::kProgramRig;
inline constexpr const char* kClockInProcess = "in-process";
inline constexpr const char* kClockLockstep = "lockstep";
inline constexpr const char* kClockRealTime = "real-time";
// Attachment names; the scenario is the complete one the run used (file,
// --gains and --override applied), as Protobuf text.
inline constexpr const char* kScenarioAttachment = "scenario.pbtxt";
inline constexpr const char* kRigAttachment = "rig.pbtxt";
inline constexpr const char* kGainsAttachment = "gains.pbtxt";

struct RunInfo {
  std::string software_version;
  std::string source;  // kSourceSim | kSourceRig
  std::string clock;   // kClockInProcess | kClockLockstep | kClockRealTime
  std::string controller;    // law at the start: "pid", "drc", "narc"
  std::string gains_preset;  // "stable", "paper", ... or empty
  std::string label;         // names the run in reports and legends
  std::string scenario;      // the scenario's name
  std::int64_t start_time_unix_ns = 0;  // wall clock, read by the caller
  // The writer's flush policy (filled in by RunWriter): bounds what a killed
  // writer lost.
  std::uint32_t flush_max_records = 0;
  double flush_max_sample_time_s = 0.0;
};

mcap::StringMap to_metadata(const RunInfo& info);
// Missing keys stay at their defaults; a number that does not parse is 0.
RunInfo run_info_from(const mcap::StringMap& entries);

// The nine parameters [a1 a2 1 | a3 a4 a5 | a6 a7 a8] (model doc eq. 4): the
// controller's nominal values, the projection box (drc, narc) and the true
// plant's (simulated plants only). Each has 9 entries or none.
struct ParameterSet {
  std::vector<double> nominal, min, max, truth;
};

mcap::StringMap to_metadata(const ParameterSet& p);
ParameterSet parameters_from(const mcap::StringMap& entries);

struct ConfigFile {
  std::string name;  // attachment name, e.g. kScenarioAttachment
  std::string text;
};

}  // namespace ehs::recording
