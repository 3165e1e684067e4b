#pragma once
// What ehs-rig waits for while one start of the rig comes up, before and
// just after the plant starts: the recorder active and matched, then the
// filter, controller and supervisor heard ACTIVE by ehs-rig's own reader
// (their reports are the run's result: timing stats, faults), then the plant,
// held until the recorder has matched it too (start_gate.h).
// A process that ends first, or the start-up timeout, stops the start with a
// RigFailure naming it. Secure, a DDS-Security handshake of ehs-rig's own
// participant with a rig process that never finishes (Fast DDS 2.9.1,
// docs/security.md "Known limits") stops it with HandshakeStalled, so the
// rig starts again, exactly as when a service reports one (exit 7): without
// that, a run whose services had their inputs went on with ehs-rig deaf to
// one of them.

#include <chrono>
#include <functional>
#include <string>

#include "services/launcher/launcher_reports.h"
#include "services/launcher/rig_processes.h"
#include "services/launcher/rig_runner.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

inline constexpr std::chrono::milliseconds kStopGrace{5000};
// How often ehs-rig looks at its processes and reports.
inline constexpr std::chrono::milliseconds kMonitorPoll{5};

class RigStartup {
 public:
  // `own`: ehs-rig's participant (the one `reports` listens with).
  RigStartup(const RigRunRequest& req, RigProcesses& procs, const LauncherReports& reports,
             const DdsParticipant& own, std::chrono::steady_clock::time_point t_start)
      : req_(req), procs_(procs), reports_(reports), own_(own), t_start_(t_start) {}

  // Waits until ready(); `not_ready` is the start-up timeout's message.
  void await(const std::function<bool()>& ready, const std::string& not_ready);
  // The recorder has matched the writers of every loop topic (loop topics are
  // volatile: a late match loses samples): then the held plant gets its go.
  void await_recorder_matched();
  // Filter, controller and supervisor heard ACTIVE: then the plant may start.
  void await_loop_services_active();
  // All four heard ACTIVE (the plant held, --hold-start), said as by
  // watch_until_all_active: then the recorder may join, one newcomer.
  void await_all_active();
  // Once per monitoring poll while the run goes: until ehs-rig has heard all
  // four loop services, says "all four services active after X s" when it
  // has (rig_bench reads it, docs/benchmarks.md), and otherwise stops the
  // start with HandshakeStalled if its own handshake with one stalled.
  void watch_until_all_active();
  bool all_active_announced() const { return announced_; }
  // After the run, for one shorter than ehs-rig's discovery of the plant:
  // says the line if the reports came late.
  void announce_if_all_active();

 private:
  void stop_if_own_handshake_stalled();

  const RigRunRequest& req_;
  RigProcesses& procs_;
  const LauncherReports& reports_;
  const DdsParticipant& own_;
  std::chrono::steady_clock::time_point t_start_;
  bool announced_ = false;
};

}  // namespace ehs::services
