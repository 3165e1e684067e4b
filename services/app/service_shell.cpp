#include "services/app/service_shell.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include "config/config_loader.h"
#include "controller/control_law_factory.h"
#include "services/app/cli_checks.h"
#include "services/app/cpu_affinity.h"
#include "services/app/cpu_wakeup_latency.h"
#include "services/app/rig_config.h"
#include "services/timing/wall_clock.h"
#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

// How long a stopping service waits for its final reports to be acknowledged
// (returns as soon as every matched reader has them; a dead reader costs it).
constexpr double kFinalReportAckWaitS = 1.0;

std::atomic<bool> g_stop{false};
std::string g_health_file;  // NOLINT: set once by service_main before any reporter

// Rewrites the health file so its mtime is now; the content is for people.
void touch_health(const std::string& service) {
  if (g_health_file.empty()) return;
  const int fd = ::open(g_health_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  const std::string line = service + " healthy\n";
  const ssize_t n = ::write(fd, line.data(), line.size());
  static_cast<void>(n);
  ::close(fd);
}

void clear_health() {
  if (!g_health_file.empty()) ::unlink(g_health_file.c_str());
}

extern "C" void on_stop_signal(int /*sig*/) { g_stop.store(true); }

}  // namespace

void add_service_options(CLI::App& app, ServiceOptions& o, bool with_trace, bool with_law) {
  app.add_option("--scenario", o.scenario, "Scenario file (a path, or a name in configs/)")
      ->capture_default_str();
  app.add_option("--gains", o.gains, "Gains preset (stable, paper) or a ControllerConfig file");
  app.add_flag("--noise", o.noise, "Switch the standard sensor noise on");
  app.add_option("--rig", o.rig, "Rig config file (clock, transport, discovery, timing)")
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id (overrides the rig config)")
      ->check(domain_id_check());
  app.add_option("--qos", o.qos, "Fast DDS XML profile file (overrides the rig config)");
  app.add_option("--duration", o.duration_s, "Stop after this many wall-clock seconds (0 = never)")
      ->check(finite_range(0.0, kMaxWallTimeS));
  if (with_trace) {
    app.add_option("--trace-out", o.trace_out, "Write this process's run record (CSV) when done");
  }
  app.add_option("--health-file", o.health_file,
                 "Keep this file fresh while every input delivers (for container health checks)");
  if (with_law) {
    app.add_option("--controller", o.law, "Control law: " + control::known_law_names())
        ->capture_default_str()
        ->check(CLI::IsMember(control::control_law_names()));
  }
}

ServiceConfig configure_service(const ServiceOptions& o) {
  ServiceConfig c;
  c.scenario = config::load_scenario(o.scenario);
  if (!o.gains.empty()) {
    config::apply_gains_preset(config::gains_preset_file(o.gains), &c.scenario);
  }
  if (o.noise) c.scenario.mutable_sensor()->set_noise_enabled(true);
  const std::string rig_path = config::resolve_config_path(o.rig);
  c.rig = load_rig_config(rig_path);
  if (o.domain >= 0) {
    c.rig.set_domain_id(static_cast<std::uint32_t>(o.domain));
    validate_rig_config(c.rig, "--domain");
  }
  if (!o.qos.empty()) c.rig.set_qos_profile_file(o.qos);
  check_rig_against_scenario(c.rig, c.scenario, rig_path);
  c.qos_file = config::resolve_config_path(c.rig.qos_profile_file());
  if (access(c.qos_file.c_str(), R_OK) != 0) {
    throw config::ConfigError(c.qos_file, 0, "qos_profile_file", "cannot read the QoS profile file");
  }
  c.settings = make_loop_settings(c.scenario, c.rig);
  return c;
}

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_stop.load(); }

namespace {

// The calling thread only (Linux applies the policy per thread).
void enter_sched_fifo(const config::RigConfig& rig, const char* service) {
  sched_param p{};
  p.sched_priority = static_cast<int>(rig.realtime_priority());
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    log_line(service, std::string("SCHED_FIFO refused (needs CAP_SYS_NICE): ") +
                          std::strerror(errno) + "; running with normal scheduling");
  }
}

}  // namespace

void apply_realtime_priority(const config::RigConfig& rig, const char* service) {
  if (rig.realtime_priority() == 0) return;
  // MCL_ONFAULT: lock pages as they are touched instead of faulting in every
  // mapping (8 MB thread stacks, DDS pools), which took each service from
  // ~25 MB to ~110 MB resident.
#ifdef MCL_ONFAULT
  constexpr int kLockFlags = MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT;
#else
  constexpr int kLockFlags = MCL_CURRENT | MCL_FUTURE;
#endif
  if (mlockall(kLockFlags) != 0) {
    log_line(service, std::string("mlockall refused: ") + std::strerror(errno));
  }
  if (rig.transport() == config::RigConfig::UDP) enter_sched_fifo(rig, service);
}

void raise_loop_thread_priority(const config::RigConfig& rig, const char* service) {
  if (rig.realtime_priority() == 0 || rig.transport() == config::RigConfig::UDP) return;
  enter_sched_fifo(rig, service);
}

void set_health_file(const std::string& path) { g_health_file = path; }

ServiceReporter::ServiceReporter(DdsParticipant& dds, std::string service)
    : dds_(dds),
      service_(std::move(service)),
      state_(dds.publisher<msg::ServiceState>(topics::kServiceState, TopicKind::kState)),
      stats_(dds.publisher<msg::TimingStats>(topics::kTimingStats, TopicKind::kState)) {
  clear_health();  // a file left by an earlier run of this container says nothing
}

ServiceReporter::~ServiceReporter() {
  clear_health();
  // The final timing report and lifecycle state are what ehs-rig and the
  // recorder print and keep: give every reader the time to acknowledge them
  // before the writers go (one 100 ms heartbeat of the state profile,
  // configs/qos/ehs_qos.xml, when nothing is lost).
  const int stats_readers = stats_->matched_readers();
  const int state_readers = state_->matched_readers();
  const bool stats_acked = stats_->wait_acknowledged(kFinalReportAckWaitS);
  const bool state_acked = state_->wait_acknowledged(kFinalReportAckWaitS);
  auto outcome = [](bool acked) { return acked ? "acknowledged" : "NOT acknowledged within the wait"; };
  log_line(service_.c_str(), "final reports: timing stats " + std::string(outcome(stats_acked)) +
                                 " by " + std::to_string(stats_readers) +
                                 " matched reader(s), lifecycle state " + outcome(state_acked) + " by " +
                                 std::to_string(state_readers) + " (wait " +
                                 seconds_text(kFinalReportAckWaitS) + ")");
}

void ServiceReporter::judge_health(const msg::TimingStats& s) {
  if (!active_ || s.final_report()) {
    clear_health();
    return;
  }
  InputHealth* in = nullptr;
  for (auto& i : inputs_) {
    if (i.topic == s.topic().to_string()) in = &i;
  }
  if (in == nullptr) {
    inputs_.push_back(InputHealth{s.topic().to_string(), 0, 0, false});
    in = &inputs_.back();
  }
  in->ok = s.received() > in->received && s.liveliness_lost() == in->liveliness_lost;
  in->received = s.received();
  in->liveliness_lost = s.liveliness_lost();
  bool all_ok = true;
  for (const auto& i : inputs_) all_ok = all_ok && i.ok;
  if (all_ok) {
    touch_health(service_);
  } else {
    clear_health();
  }
}

void ServiceReporter::state(msg::LifecycleState s, const std::string& detail) {
  active_ = s == msg::LIFECYCLE_ACTIVE;
  if (!active_) clear_health();
  msg::ServiceState m;
  m.service(service_);
  m.pid(static_cast<long long>(getpid()));
  m.state(s);
  m.detail(detail.substr(0, 255));
  m.publish_time_ns(wall_clock_ns());
  state_->publish(m);
}

void ServiceReporter::stats(const msg::TimingStats& s) {
  stats_->publish(s);
  judge_health(s);
}

bool CutOffTimer::update(const std::vector<int>& input_writers,
                         const std::vector<int>& output_readers, std::int64_t now_ns) {
  if (limit_ns_ <= 0 || input_writers.empty()) return false;
  if (fired_) return true;
  if (seen_.size() != input_writers.size()) seen_.assign(input_writers.size(), false);
  bool all_seen = true;
  bool any_matched = false;
  for (std::size_t i = 0; i < input_writers.size(); ++i) {
    seen_[i] = seen_[i] || input_writers[i] > 0;
    all_seen = all_seen && seen_[i];
    any_matched = any_matched || input_writers[i] > 0;
  }
  for (const int n : output_readers) any_matched = any_matched || n > 0;
  armed_ = armed_ || all_seen;
  if (!armed_ || any_matched) {
    unmatched_since_ns_.reset();
    return false;
  }
  if (!unmatched_since_ns_) unmatched_since_ns_ = now_ns;
  fired_ = now_ns - *unmatched_since_ns_ > limit_ns_;
  return fired_;
}

CutOffWatch::CutOffWatch(const config::RigTiming& timing, const char* service)
    : service_(service),
      limit_s_(timing.exit_when_cut_off_s()),
      timer_(to_ns(timing.exit_when_cut_off_s())) {}

bool CutOffWatch::ok(std::int64_t now_ns) {
  if (limit_s_ <= 0) return true;
  if (timer_.fired()) return false;
  in_counts_.resize(inputs_.size());
  out_counts_.resize(outputs_.size());
  for (std::size_t i = 0; i < inputs_.size(); ++i) in_counts_[i] = inputs_[i]->matched_writers();
  for (std::size_t j = 0; j < outputs_.size(); ++j) out_counts_[j] = outputs_[j]();
  if (!timer_.update(in_counts_, out_counts_, now_ns)) return true;
  char text[160];
  std::snprintf(text, sizeof text, "every input%s has been unmatched for %.1f s (network cut?)",
                outputs_.empty() ? "" : " and output", limit_s_);
  what_ = text;
  log_line(service_, what_ + "; exiting with code " + std::to_string(kExitCutOff) +
                         " so the restart policy starts a fresh participant");
  return false;
}

bool run_until_stopped(std::chrono::nanoseconds period, double duration_s,
                       const std::function<bool(std::int64_t now_ns)>& body) {
  const auto start = std::chrono::steady_clock::now();
  const auto limit = std::chrono::duration<double>(duration_s);
  auto next = start;
  while (!stop_requested()) {
    if (duration_s > 0 && std::chrono::steady_clock::now() - start >= limit) return true;
    if (!body(wall_clock_ns())) return false;
    next += period;
    std::this_thread::sleep_until(next);
    const auto now = std::chrono::steady_clock::now();
    if (now > next + period) next = now;  // fell behind: skip, never burst
  }
  return true;
}

void log_line(const char* service, const std::string& text) {
  std::fprintf(stderr, "%s: %s\n", service, text.c_str());
  std::fflush(stderr);
}

int service_main(const char* name, int argc, char** argv, bool with_trace, bool with_law,
                 const std::function<int(const ServiceOptions&, const ServiceConfig&)>& service) {
  CLI::App app{std::string(name) + ": one process of the distributed EHS rig (docs/distributed-rig.md)"};
  ServiceOptions o;
  add_service_options(app, o, with_trace, with_law);
  CLI11_PARSE(app, argc, argv);
  install_stop_signals();
  set_health_file(o.health_file);
  ServiceConfig c;
  try {
    c = configure_service(o);
  } catch (const config::ConfigError& e) {
    log_line(name, std::string("configuration error: ") + e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    log_line(name, std::string("configuration error: ") + e.what());
    return kExitConfig;
  }
  // Before any thread exists, so all of them inherit it; before joining the domain.
  const std::string pinned = apply_cpu_affinity(c.rig, name);
  if (!pinned.empty()) {
    log_line(name, "configuration error: " + pinned);
    return kExitConfig;
  }
  try {
    apply_realtime_priority(c.rig, name);
    const CpuWakeupLatencyRequest wakeup(c.rig.cpu_wakeup_latency_us());
    if (!wakeup.error().empty()) {
      log_line(name, "CPU wake-up latency request refused (" + wakeup.error() +
                         "); idle CPUs keep their default states");
    }
    return service(o, c);
  } catch (const DdsError& e) {
    log_line(name, std::string("DDS: ") + e.what());
    return kExitMiddleware;
  } catch (const std::exception& e) {
    log_line(name, e.what());
    return kExitFailure;
  }
}

}  // namespace ehs::services
