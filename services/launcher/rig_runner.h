#pragma once
// One run of the distributed rig on this machine: what `ehs-rig run` and
// `ehs-rig table1` do. Starts every process (and the discovery server when
// the rig config asks for it), waits for the scenario to complete, stops
// everything cleanly, and joins the processes' run records into the same
// per-sample record and metrics ehs-sim produces. Optionally ehs-recorder
// records every topic of the run. A child that dies, a
// service that reports FAILED, or a run that outlives its time limit is a
// RigFailure naming the process and the reason.

#include <sys/types.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "controller/control_law_factory.h"
#include "idl/ehs_config.pb.h"
#include "idl/ehs_rig.pb.h"
#include "idl/ehs_topics.h"
#include "run/loop_sample.h"
#include "run/tracking_metrics.h"
#include "services/launcher/run_records.h"

namespace ehs::services {

// ehs-rig's exit status when every process ran to its end but the
// supervisor's run ended with a latched fault (FAULT or ESTOP): the result is
// not a tracking run (docs/distributed-rig.md, exit codes). 0-5 are the
// services' codes (services/app/exit_codes.h).
inline constexpr int kExitRunFaulted = 6;

class RigFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RigRunRequest {
  config::Scenario scenario;  // effective: gains and noise already applied
  std::string law = control::default_law_name();
  config::RigConfig rig;      // effective: domain override applied
  std::string qos_file;       // resolved path
  std::string bin_dir;        // where ehs-plant & co. are
  std::string work_dir;       // created; scenario, rig config, run records, logs
  double timeout_s = 0;       // 0 = startup timeout + 2 x duration + a margin
  bool verbose = true;        // progress lines on stderr
  // Non-empty: ehs-recorder records the run to this file (docs/recording.md).
  // It starts first (its readers exist before the first sample) and stops
  // last (after every final report).
  std::string record_file;
  std::string record_label;   // legend name; empty = "<law> <scenario> (rig)"
  // The process group every child joins (RunGuardian::process_group), or
  // ChildProcess::kSameGroup.
  pid_t process_group = -1;
};

struct RigRunResult {
  std::vector<run::LoopSample> samples;  // one per plant sample, ehs-sim's LoopSample
  run::TrackingMetrics metrics;
  std::vector<msg::TimingStats> stats;   // final report of every service and input topic
  std::string supervisor_detail;         // the supervisor's last lifecycle detail (fault reason)
  // The supervisor's last status said FAULT or ESTOP: the run ended with a
  // latched fault (its reason in supervisor_detail); ehs-rig run exits
  // kExitRunFaulted.
  bool fault_latched = false;
  double wall_time_s = 0;
};

RigRunResult run_rig(const RigRunRequest& request);

// Directory of the running executable (to find the sibling service binaries).
std::string own_directory();

}  // namespace ehs::services
