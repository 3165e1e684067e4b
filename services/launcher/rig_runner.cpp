#include "services/launcher/rig_runner.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <iostream>
#include <thread>

#include <google/protobuf/text_format.h>

#include "config/config_error.h"
#include "controller/reference_generator.h"
#include "services/app/trace_files.h"
#include "services/launcher/child_process.h"
#include "services/pubsub/dds_participant.h"
#include "services/recorder/recorder_status.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr std::chrono::milliseconds kMonitorPoll{5};
constexpr std::chrono::milliseconds kStopGrace{5000};
// The recorder closes its file and tears down one reader per rig topic; give it
// longer, and if it still hangs, kill it and keep the run: its file reads back
// to its last complete record (docs/recording.md), so the run's result stands.
constexpr std::chrono::milliseconds kRecorderStopGrace{15000};
constexpr std::chrono::milliseconds kFinalReportWait{300};
constexpr double kTimeoutMarginS = 30.0;
constexpr std::size_t kLogTailLines = 8;
constexpr const char* kDiscoveryServer = "fast-discovery-server";
constexpr const char* kRecorder = topics::kServiceRecorder;

void write_text(const std::string& path, const google::protobuf::Message& m) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(m, &text);
  std::ofstream out(path);
  out << "# Written by ehs-rig for one run; every service of the run loads it.\n" << text;
  if (!out) throw RigFailure(path + ": cannot write");
}

std::string log_tail(const std::string& path) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > kLogTailLines) lines.pop_front();
  }
  std::string out;
  for (const std::string& l : lines) out += "\n    " + l;
  return out;
}

// What the launcher hears on the state topics.
struct Reports {
  std::mutex mu;
  std::map<std::string, msg::ServiceState> states;
  std::map<std::string, msg::TimingStats> finals;  // key: service + topic
  std::optional<msg::SupervisorStatus> supervisor;  // its newest status
};

std::vector<run::LoopSample> join_records(const config::Scenario& scenario,
                                          const std::vector<PlantTraceRow>& plant,
                                          const std::vector<ControllerTraceRow>& ctrl) {
  const control::ReferenceGenerator reference(scenario.reference());
  std::map<std::uint64_t, const ControllerTraceRow*> by_k;
  for (const ControllerTraceRow& r : ctrl) by_k[r.k] = &r;
  std::vector<run::LoopSample> out;
  out.reserve(plant.size());
  for (const PlantTraceRow& p : plant) {
    run::LoopSample s;
    s.k = p.k;
    s.t = p.t;
    s.truth = p.truth;
    s.load_force_n = p.load_force_n;
    s.true_xb3 = p.true_xb3;
    s.sensor = p.sensor;
    s.u_applied_ma = p.u_applied_ma;
    const auto it = by_k.find(p.k);
    if (it != by_k.end()) {
      s.reference = it->second->reference;
      s.filtered = it->second->filtered;
      s.control = it->second->output;
    } else {
      s.reference = reference.at(p.t);  // the controller never saw this sample
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace

std::uint64_t rig_bytes_per_sample() {
  return sizeof(PlantTraceRow) + sizeof(ControllerTraceRow) + sizeof(run::LoopSample);
}

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

void check_run_fits_in_memory(const config::Scenario& scenario, const std::string& file,
                              std::uint64_t memory_bytes) {
  const double samples = std::ceil(scenario.duration_s() / scenario.sample_time_s());
  const double per_sample = static_cast<double>(rig_bytes_per_sample());
  if (samples * per_sample <= static_cast<double>(memory_bytes)) return;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  const double max_s =
      std::floor(static_cast<double>(memory_bytes) / per_sample) * scenario.sample_time_s();
  char text[256];
  std::snprintf(text, sizeof text,
                "%.6g s is %.6g samples; ehs-rig keeps %.0f bytes per sample in memory at the end "
                "of a run, more than this machine's %.3g GiB: at most %.6g s",
                scenario.duration_s(), samples, per_sample,
                static_cast<double>(memory_bytes) / kGiB, max_s);
  throw config::ConfigError(file, 0, "duration_s", text);
}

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
  mkdir(req.work_dir.c_str(), 0755);
  const std::string scenario_file = req.work_dir + "/scenario.pbtxt";
  const std::string rig_file = req.work_dir + "/rig.pbtxt";
  const std::string plant_record = req.work_dir + "/plant.csv";
  const std::string controller_record = req.work_dir + "/controller.csv";
  write_text(scenario_file, req.scenario);
  config::RigConfig rig = req.rig;
  if (!req.record_file.empty() && rig.clock() == config::RigConfig::LOCKSTEP) {
    // Filter, supervisor and recorder hear sample 0 (idl/ehs_rig.proto).
    constexpr std::uint32_t kSensorReadersWithRecorder = 3;
    rig.mutable_timing()->set_min_sensor_readers(kSensorReadersWithRecorder);
  }
  write_text(rig_file, rig);
  std::remove(plant_record.c_str());
  std::remove(controller_record.c_str());

  auto say = [&](const std::string& text) {
    if (req.verbose) std::fprintf(stderr, "ehs-rig: %s\n", text.c_str());
  };

  // The launcher listens to the state topics: progress and final timing reports.
  DdsParticipant dds(req.rig, req.qos_file, topics::kServiceLauncher);
  Reports reports;
  auto states = dds.subscribe<msg::ServiceState>(
      topics::kServiceState, TopicKind::kState,
      [&reports](const msg::ServiceState& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(reports.mu);
        reports.states[m.service().to_string()] = m;
      });
  auto stats = dds.subscribe<msg::TimingStats>(
      topics::kTimingStats, TopicKind::kState, [&reports](const msg::TimingStats& m, std::int64_t) {
        if (!m.final_report()) return;
        std::lock_guard<std::mutex> lock(reports.mu);
        reports.finals[m.service().to_string() + " " + m.topic().to_string()] = m;
      });

  auto supervisor_status = dds.subscribe<msg::SupervisorStatus>(
      topics::kSupervisorStatus, TopicKind::kState,
      [&reports](const msg::SupervisorStatus& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(reports.mu);
        reports.supervisor = m;
      });

  std::vector<std::unique_ptr<ChildProcess>> children;
  auto start = [&](const std::string& name, std::vector<std::string> argv) -> ChildProcess& {
    children.push_back(std::make_unique<ChildProcess>(name, argv, req.work_dir + "/" + name + ".log",
                                                      req.process_group));
    say("started " + name + " (pid " + std::to_string(children.back()->pid()) + ")");
    return *children.back();
  };
  const config::RigDiscovery& disc = req.rig.discovery();
  if (disc.mode() == config::RigDiscovery::SERVER && disc.launch_server()) {
    start(kDiscoveryServer,
          {kDiscoveryServer, "-i", "0", "-l", disc.server_address(), "-p",
           std::to_string(disc.server_port())});
  }
  const std::vector<std::string> common = {"--scenario", scenario_file, "--rig", rig_file, "--qos",
                                           req.qos_file};
  auto argv_for = [&](const char* service, std::vector<std::string> extra) {
    std::vector<std::string> a = {req.bin_dir + "/" + service};
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  if (!req.record_file.empty()) {
    std::vector<std::string> extra = {"--out", req.record_file, "--controller", req.law};
    if (!req.record_label.empty()) extra.insert(extra.end(), {"--label", req.record_label});
    // The scenario file has the gains applied; --gains would apply them again.
    ChildProcess& recorder = start(kRecorder, argv_for(kRecorder, extra));
    // Its readers must exist before the first sample is published.
    const auto ready_by = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(req.rig.timing().startup_timeout_s());
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(reports.mu);
        const auto it = reports.states.find(kRecorder);
        if (it != reports.states.end() && it->second.state() == msg::LIFECYCLE_ACTIVE) break;
      }
      if (recorder.poll() || std::chrono::steady_clock::now() > ready_by) {
        const std::string why = recorder.poll() ? recorder.describe() : "did not become active";
        recorder.stop(kStopGrace);
        throw RigFailure(std::string(kRecorder) + " " + why + " before the run started" +
                         "\n  last lines of " + kRecorder + ".log:" +
                         log_tail(req.work_dir + "/" + kRecorder + ".log"));
      }
      std::this_thread::sleep_for(kMonitorPoll);
    }
  }
  start(topics::kServiceSupervisor, argv_for(topics::kServiceSupervisor, {}));
  start(topics::kServiceController,
        argv_for(topics::kServiceController,
                 {"--controller", req.law, "--trace-out", controller_record}));
  start(topics::kServiceFilter, argv_for(topics::kServiceFilter, {}));
  if (!req.record_file.empty()) {
    // The recorder must hear the filter, controller and supervisor before the
    // first sample: loop topics are volatile, a late match loses samples.
    const auto ready_by = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(req.rig.timing().startup_timeout_s());
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(reports.mu);
        const auto it = reports.states.find(kRecorder);
        if (it != reports.states.end() &&
            recorder::matched_from_detail(it->second.detail().to_string()) >=
                recorder::kLoopTopics - 1) {
          break;
        }
      }
      for (auto& c : children) {
        if (c->poll()) {
          throw RigFailure(c->name() + " " + c->describe() + " before the run started" +
                           "\n  last lines of " + c->name() + ".log:" +
                           log_tail(req.work_dir + "/" + c->name() + ".log"));
        }
      }
      if (std::chrono::steady_clock::now() > ready_by) {
        throw RigFailure(std::string(kRecorder) + " did not match the loop writers within " +
                         std::to_string(req.rig.timing().startup_timeout_s()) + " s");
      }
      std::this_thread::sleep_for(kMonitorPoll);
    }
  }
  ChildProcess& plant =
      start(topics::kServicePlant, argv_for(topics::kServicePlant, {"--trace-out", plant_record}));

  // The recorder after the services (it records their final reports), the
  // discovery server last.
  auto stop_order = [&children] {
    std::vector<ChildProcess*> order;
    ChildProcess* server = nullptr;
    ChildProcess* recorder = nullptr;
    for (auto& c : children) {
      if (c->name() == kDiscoveryServer) {
        server = c.get();
      } else if (c->name() == kRecorder) {
        recorder = c.get();
      } else {
        order.push_back(c.get());
      }
    }
    if (recorder) order.push_back(recorder);
    if (server) order.push_back(server);
    return order;
  };
  const double timeout_s = req.timeout_s > 0 ? req.timeout_s
                                             : req.rig.timing().startup_timeout_s() +
                                                   2 * req.scenario.duration_s() + kTimeoutMarginS;
  const auto deadline = t_start + std::chrono::duration<double>(timeout_s);
  auto fail = [&](const std::string& why, const ChildProcess* who) {
    std::string text = why;
    {
      std::lock_guard<std::mutex> lock(reports.mu);
      for (const auto& [name, st] : reports.states) {
        if (st.state() == msg::LIFECYCLE_FAILED) text += "; " + name + " reported: " + st.detail().to_string();
      }
    }
    if (who) {
      text += "\n  last lines of " + who->name() + ".log:" +
              log_tail(req.work_dir + "/" + who->name() + ".log");
    }
    // Let the survivors react first (the supervisor's safe state, the plant's
    // record of it) for one participant lease, then stop them.
    std::this_thread::sleep_for(std::chrono::duration<double>(req.rig.timing().participant_lease_s()));
    for (ChildProcess* c : stop_order()) c->stop(kStopGrace);
    throw RigFailure(text);
  };
  bool all_active = false;
  while (!plant.poll()) {
    for (auto& c : children) {
      if (c.get() != &plant && c->poll()) {
        fail(c->name() + " (pid " + std::to_string(c->pid()) + ") " + c->describe() +
                 " before the scenario completed",
             c.get());
      }
    }
    if (!all_active) {
      std::lock_guard<std::mutex> lock(reports.mu);
      int active = 0;
      for (const char* s : {topics::kServicePlant, topics::kServiceFilter,
                            topics::kServiceController, topics::kServiceSupervisor}) {
        const auto it = reports.states.find(s);
        if (it != reports.states.end() && it->second.state() == msg::LIFECYCLE_ACTIVE) ++active;
      }
      if (active == 4) {
        all_active = true;
        say("all four services active; running " + req.scenario.name() + " with " + req.law);
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      fail("the run did not finish within " + std::to_string(timeout_s) + " s", &plant);
    }
    std::this_thread::sleep_for(kMonitorPoll);
  }
  if (!plant.exited_ok()) {
    fail(std::string(topics::kServicePlant) + " (pid " + std::to_string(plant.pid()) + ") " +
             plant.describe(),
         &plant);
  }
  // The scenario is complete: stop the others cleanly (SIGTERM: safe state, final reports).
  // Start order (the supervisor first: the valve goes to its safe state
  // before its controller leaves), the discovery server last. It has no
  // SIGTERM handler, so ending by that signal is its clean stop.
  std::string unclean;
  for (ChildProcess* c : stop_order()) {
    if (c == &plant) continue;
    // Reliable final reports reach the recorder within the writers' own
    // acknowledgement wait; give them that before stopping it.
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

  RigRunResult result;
  result.samples = join_records(req.scenario, read_plant_trace(plant_record),
                                read_controller_trace(controller_record));
  const control::ReferenceGenerator reference(req.scenario.reference());
  run::TrackingMetricsAccumulator metrics(reference.fundamental_hz(), run::kDefaultSettleTimeS,
                                          req.scenario.controller().current_limit_ma());
  for (const run::LoopSample& s : result.samples) {
    metrics.add(s.t, s.reference.xd, s.truth.x1, s.u_applied_ma);
  }
  result.metrics = metrics.result();
  {
    std::lock_guard<std::mutex> lock(reports.mu);
    for (const auto& [key, st] : reports.finals) result.stats.push_back(st);
    for (const char* service : {topics::kServicePlant, topics::kServiceFilter,
                                topics::kServiceController, topics::kServiceSupervisor}) {
      bool reported = false;
      for (const auto& [key, st] : reports.finals) reported = reported || st.service() == service;
      if (reported) continue;
      for (std::string& line : logged_timing_lines(req.work_dir + "/" + service + ".log", service)) {
        result.stats_from_logs.push_back(std::move(line));
      }
    }
    const auto sup = reports.states.find(topics::kServiceSupervisor);
    if (sup != reports.states.end()) result.supervisor_detail = sup->second.detail().to_string();
    result.fault_latched = reports.supervisor && (reports.supervisor->mode() == msg::MODE_FAULT ||
                                                  reports.supervisor->mode() == msg::MODE_ESTOP);
    if (result.fault_latched && result.supervisor_detail.empty()) {
      result.supervisor_detail = reports.supervisor->fault_reason().to_string();
    }
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

std::vector<std::string> logged_timing_lines(const std::string& log_path,
                                             const std::string& service) {
  std::vector<std::string> lines;
  std::ifstream in(log_path);
  const std::string prefix = service + ": ";
  const std::string hop = " @ " + service + ": ";
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0 && line.find(hop) != std::string::npos) {
      lines.push_back(line.substr(prefix.size()));
    }
  }
  return lines;
}

}  // namespace ehs::services
