#include "services/launcher/rig_runner.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include <google/protobuf/text_format.h>

#include "services/app/start_gate.h"
#include "services/app/trace_files.h"
#include "services/launcher/handshake_retry.h"
#include "services/launcher/launcher_reports.h"
#include "services/launcher/rig_processes.h"
#include "services/launcher/rig_startup.h"
#include "services/launcher/run_records.h"
#include "services/pubsub/dds_participant.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

// The recorder closes its file and tears down one reader per rig topic; give it
// longer, and if it still hangs, kill it and keep the run: its file reads back
// to its last complete record (docs/recording.md), so the run's result stands.
constexpr std::chrono::milliseconds kRecorderStopGrace{15000};
// Reliable final reports reach the recorder and ehs-rig within the writers'
// own acknowledgement wait; give them that before the next stop.
constexpr std::chrono::milliseconds kFinalReportWait{300};
constexpr double kTimeoutMarginS = 30.0;
constexpr const char* kRecorder = topics::kServiceRecorder;

// The files of one run in its folder.
struct RunFiles {
  std::string scenario, rig, plant_record, controller_record;
};

void write_text(const std::string& path, const google::protobuf::Message& m) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(m, &text);
  std::ofstream out(path);
  out << "# Written by ehs-rig for one run; every service of the run loads it.\n" << text;
  if (!out) throw RigFailure(path + ": cannot write");
}

// The effective scenario and rig config every service of the run loads; no
// record left from an earlier run.
RunFiles prepare_run_folder(const RigRunRequest& req) {
  mkdir(req.work_dir.c_str(), 0755);
  const RunFiles f{req.work_dir + "/scenario.pbtxt", req.work_dir + "/rig.pbtxt",
                   req.work_dir + "/plant.csv", req.work_dir + "/controller.csv"};
  write_text(f.scenario, req.scenario);
  config::RigConfig rig = req.rig;
  if (!req.record_file.empty() && rig.clock() == config::RigConfig::LOCKSTEP) {
    // Filter, supervisor and recorder hear sample 0 (idl/ehs_rig.proto).
    constexpr std::uint32_t kSensorReadersWithRecorder = 3;
    rig.mutable_timing()->set_min_sensor_readers(kSensorReadersWithRecorder);
  }
  write_text(f.rig, rig);
  std::remove(f.plant_record.c_str());
  std::remove(f.controller_record.c_str());
  return f;
}

std::vector<std::string> service_argv(const RigRunRequest& req, const RunFiles& f,
                                      const char* service, std::vector<std::string> extra) {
  std::vector<std::string> a = {req.bin_dir + "/" + service, "--scenario", f.scenario,
                                "--rig",  f.rig,              "--qos",      req.qos_file};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// The recorder last, beside the held plant (--hold-start): the plant steps
// only once the recorder has matched it, so sample 0 is in the file.
void start_recorder(const RigRunRequest& req, const RunFiles& f, RigProcesses& procs,
                    const LauncherReports& reports, RigStartup& startup) {
  std::vector<std::string> extra = {"--out", req.record_file, "--controller", req.law};
  if (!req.record_label.empty()) extra.insert(extra.end(), {"--label", req.record_label});
  // The scenario file has the gains applied; --gains would apply them again.
  procs.start(kRecorder, service_argv(req, f, kRecorder, extra));
  startup.await([&] { return reports.active(kRecorder); },
                std::string(kRecorder) + " did not become active before the run started");
}

void start_loop_services(const RigRunRequest& req, const RunFiles& f, RigProcesses& procs) {
  procs.start(topics::kServiceSupervisor, service_argv(req, f, topics::kServiceSupervisor, {}));
  procs.start(topics::kServiceController,
              service_argv(req, f, topics::kServiceController,
                           {"--controller", req.law, "--trace-out", f.controller_record}));
  procs.start(topics::kServiceFilter, service_argv(req, f, topics::kServiceFilter, {}));
}

// Let the survivors react first (the supervisor's safe state, the plant's
// record of it) for one participant lease, then stop them.
[[noreturn]] void fail(const RigRunRequest& req, RigProcesses& procs,
                       const LauncherReports& reports, const std::string& why,
                       const ChildProcess& who) {
  const std::string text = why + reports.failures() + procs.log_tail(who.name());
  std::this_thread::sleep_for(std::chrono::duration<double>(req.rig.timing().participant_lease_s()));
  procs.stop_all(kStopGrace);
  throw RigFailure(text);
}

// Until the plant ends the scenario: any other process that ends, or the
// run's time limit, is a failure.
void run_to_the_end(const RigRunRequest& req, RigProcesses& procs, const LauncherReports& reports,
                    RigStartup& startup, ChildProcess& plant,
                    std::chrono::steady_clock::time_point t_start) {
  const double timeout_s = req.timeout_s > 0 ? req.timeout_s
                                             : req.rig.timing().startup_timeout_s() +
                                                   2 * req.scenario.duration_s() + kTimeoutMarginS;
  const auto deadline = t_start + std::chrono::duration<double>(timeout_s);
  while (!plant.poll()) {
    if (ChildProcess* c = procs.first_ended(&plant); c != nullptr && handshake_stalled(*c)) {
      const std::string why = c->name() + " " + c->describe() + procs.log_tail(c->name());
      procs.stop_all(kStopGrace);
      throw HandshakeStalled(why);
    }
    if (ChildProcess* c = procs.first_ended(&plant)) {
      fail(req, procs, reports,
           c->name() + " (pid " + std::to_string(c->pid()) + ") " + c->describe() +
               " before the scenario completed",
           *c);
    }
    startup.watch_until_all_active();
    if (std::chrono::steady_clock::now() > deadline) {
      fail(req, procs, reports, "the run did not finish within " + std::to_string(timeout_s) + " s",
           plant);
    }
    std::this_thread::sleep_for(kMonitorPoll);
  }
  if (handshake_stalled(plant)) {
    const std::string why = plant.name() + " " + plant.describe() + procs.log_tail(plant.name());
    procs.stop_all(kStopGrace);
    throw HandshakeStalled(why);
  }
  if (!plant.exited_ok()) {
    fail(req, procs, reports,
         std::string(topics::kServicePlant) + " (pid " + std::to_string(plant.pid()) + ") " +
             plant.describe(),
         plant);
  }
}

// The scenario is complete: the others stop cleanly (SIGTERM: safe state,
// final reports) in stop order. The discovery server has no SIGTERM handler,
// so ending by that signal is its clean stop.
void stop_services(RigProcesses& procs, const ChildProcess& plant) {
  std::string unclean;
  for (ChildProcess* c : procs.stop_order()) {
    if (c == &plant) continue;
    const bool recorder = c->name() == kRecorder;
    if (recorder) std::this_thread::sleep_for(kFinalReportWait);
    c->stop(recorder ? kRecorderStopGrace : kStopGrace);
    const bool server = c->name() == kDiscoveryServer;
    const bool clean = c->exited_ok() || (server && WIFSIGNALED(c->status()) &&
                                          WTERMSIG(c->status()) == SIGTERM);
    if (!clean && recorder) {
      std::cerr << "ehs-rig: warning: " << kRecorder << " did not stop cleanly ("
                << c->describe() << "); its recording reads back to its last complete record\n";
    } else if (!clean) {
      unclean += " " + c->name() + " " + c->describe() + ";";
    }
  }
  if (!unclean.empty()) throw RigFailure("processes did not stop cleanly:" + unclean);
  std::this_thread::sleep_for(kFinalReportWait);
}

RigRunResult collect_result(const RigRunRequest& req, const RunFiles& f,
                            const LauncherReports& reports,
                            std::chrono::steady_clock::time_point t_start) {
  RigRunResult result;
  result.samples = join_records(req.scenario, read_plant_trace(f.plant_record),
                                read_controller_trace(f.controller_record));
  result.metrics = run_metrics(req.scenario, result.samples);
  result.stats = reports.finals();
  result.supervisor_detail = reports.detail(topics::kServiceSupervisor);
  result.fault_latched = reports.fault_latched();
  if (result.fault_latched && result.supervisor_detail.empty()) {
    result.supervisor_detail = reports.supervisor_fault();
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

// One start of the whole rig, from an empty run folder to the result.
RigRunResult run_rig_once(const RigRunRequest& req, std::chrono::steady_clock::time_point t_start) {
  const RunFiles files = prepare_run_folder(req);
  // The launcher listens to the state topics: progress and final timing reports.
  DdsParticipant dds(req.rig, req.qos_file, topics::kServiceLauncher);
  const LauncherReports reports(dds);
  RigProcesses procs(req.work_dir, req.verbose, req.process_group);
  const config::RigDiscovery& disc = req.rig.discovery();
  if (disc.mode() == config::RigDiscovery::SERVER && disc.launch_server()) {
    procs.start(kDiscoveryServer, {kDiscoveryServer, "-i", "0", "-l", disc.server_address(), "-p",
                                   std::to_string(disc.server_port())});
  }
  RigStartup startup(req, procs, reports, dds, t_start);
  const bool recording = !req.record_file.empty();
  start_loop_services(req, files, procs);
  startup.await_loop_services_active();
  std::vector<std::string> plant_extra = {"--trace-out", files.plant_record};
  if (recording) plant_extra.push_back("--hold-start");
  ChildProcess& plant =
      procs.start(topics::kServicePlant,
                  service_argv(req, files, topics::kServicePlant, std::move(plant_extra)));
  if (recording) {
    // One newcomer at a time: Fast DDS 2.9.1's handshakes race when a
    // participant discovers two at once (docs/security.md, "Known limits"),
    // so the recorder joins only once ehs-rig has heard the held plant.
    startup.await_all_active();
    start_recorder(req, files, procs, reports, startup);
    // Its sensor writer matched by the recorder's reader, not only the other
    // way round: then sample 0 is in the file (start_gate.h).
    startup.await_recorder_matched();
    plant.signal(kStartGateSignal);
  }
  run_to_the_end(req, procs, reports, startup, plant, t_start);
  stop_services(procs, plant);
  // A run shorter than ehs-rig's own discovery of the plant: its report came late.
  startup.announce_if_all_active();
  return collect_result(req, files, reports, t_start);
}

}  // namespace

std::string own_directory() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string path(buf, static_cast<std::size_t>(n));
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

RigRunResult run_rig(const RigRunRequest& req) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::uint32_t attempts =
      req.rig.security().enabled() ? req.rig.security().start_attempts() : 1;
  return retry_stalled_handshakes(attempts, [&] { return run_rig_once(req, t_start); });
}

}  // namespace ehs::services
