#pragma once
// What every rig executable shares (style lesson 12): the command line, the
// configure step (load + validate every file before joining the DDS domain),
// the stop signals, the lifecycle reports on ehs/service_state and the timing
// reports on ehs/timing_stats, and the exit codes.
//
//   configure   parse and validate scenario + rig config; errors exit 2 here
//   activate    join the domain, create readers and writers, report ACTIVE
//   run         until SIGINT/SIGTERM, --duration, or the service's own end
//   deactivate  safe state where the service has one, final reports, leave

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_rig.pb.h"
#include "idl/ehs_topics.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitConfig = 2;          // refused before joining the domain
inline constexpr int kExitStartupTimeout = 3;  // an input never delivered a first sample
inline constexpr int kExitMiddleware = 4;      // Fast DDS refused (participant, profile file)
inline constexpr int kExitCutOff = 5;          // cut off the network: see CutOffWatch

struct ServiceOptions {
  std::string scenario = "condition1_nominal.pbtxt";
  std::string gains;          // optional gains preset merged into the scenario
  bool noise = false;         // switch the standard sensor noise on
  std::string rig = "rig/lockstep.pbtxt";
  int domain = -1;            // overrides the rig config's domain_id when >= 0
  std::string qos;            // overrides the rig config's qos_profile_file
  double duration_s = 0;      // wall-clock limit, 0 = none
  std::string trace_out;      // plant, controller: the run record for ehs-rig
  std::string law = "narc";   // controller only
  std::string health_file;    // touched while healthy (see ServiceReporter), "" = none
};

struct ServiceConfig {
  config::Scenario scenario;
  config::RigConfig rig;
  std::string qos_file;  // resolved
  LoopSettings settings;
};

void add_service_options(CLI::App& app, ServiceOptions& o, bool with_trace, bool with_law);

// Loads and validates everything; throws config::ConfigError.
ServiceConfig configure_service(const ServiceOptions& o);

// SIGINT / SIGTERM set the stop flag; the loops poll it.
void install_stop_signals();
bool stop_requested();

// Real-time scheduling when the rig config asks for it (realtime_priority >
// 0), in two steps: Fast DDS 2.9 has no per-thread settings, and a thread
// inherits the policy of the thread that creates it. Both report a refusal
// on stderr and carry on.
//
// Step 1, at start-up: locks memory; over UDP also SCHED_FIFO at once, since
// the participant's receive threads carry the loop samples there.
void apply_realtime_priority(const config::RigConfig& rig, const char* service);
// Step 2, right after the DDS participant exists and before any reader: on
// shared memory, SCHED_FIFO for the calling (loop) thread, so the readers'
// data-sharing listeners, which carry the loop samples, inherit it, while the
// participant's own threads stay at normal priority: its event thread
// re-arms the deadline timers on every sample and would otherwise compete
// with the loop for the CPU (measured in docs/benchmarks.md).
void raise_loop_thread_priority(const config::RigConfig& rig, const char* service);

// The file --health-file names ("" = none); set by service_main.
void set_health_file(const std::string& path);

// Publishes this process's lifecycle state and timing statistics.
//
// Health (for container health checks, docs/containers.md): while ACTIVE, each
// periodic stats report judges its input topic; the health file is rewritten
// (fresh mtime) when every input reported so far received new samples since
// its previous report without losing the writer's liveliness, and removed
// otherwise and on any other lifecycle state. A checker treats a file older
// than a few stats periods as unhealthy (a hung loop stops reporting).
class ServiceReporter {
 public:
  ServiceReporter(DdsParticipant& dds, std::string service);
  ~ServiceReporter();
  void state(msg::LifecycleState s, const std::string& detail);
  void stats(const msg::TimingStats& s);
  const std::string& service() const { return service_; }
  // The participant's incompatible-QoS events (empty: none).
  std::string qos_mismatches() const { return dds_.qos_mismatches().summary(); }

 private:
  struct InputHealth {
    std::string topic;
    unsigned long long received = 0;
    unsigned long long liveliness_lost = 0;
    bool ok = false;
  };
  void judge_health(const msg::TimingStats& s);

  DdsParticipant& dds_;
  std::string service_;
  std::unique_ptr<Publisher<msg::ServiceState>> state_;
  std::unique_ptr<Publisher<msg::TimingStats>> stats_;
  bool active_ = false;
  std::vector<InputHealth> inputs_;
};

// RigTiming.exit_when_cut_off_s as a pure timer (the clock is an argument).
// Armed once every input has had a matched writer; then fires when no input
// has a matched writer and no output a matched reader for longer than the
// limit, and stays fired. Outputs count too: a service whose plant finished
// (its input gone, its readers still there) is not cut off, a service
// without any peer is.
class CutOffTimer {
 public:
  // limit_ns <= 0: never fires.
  explicit CutOffTimer(std::int64_t limit_ns) : limit_ns_(limit_ns) {}
  // input_writers[i]: writers matched to input i now; output_readers[j]:
  // readers matched to output j now. Same sizes at every call.
  bool update(const std::vector<int>& input_writers, const std::vector<int>& output_readers,
              std::int64_t now_ns);
  bool armed() const { return armed_; }
  bool fired() const { return fired_; }
  // Since when nothing is matched (while armed), for the log line.
  std::optional<std::int64_t> unmatched_since_ns() const { return unmatched_since_ns_; }

 private:
  std::int64_t limit_ns_;
  std::vector<bool> seen_;  // input i had a matched writer once
  bool armed_ = false;
  bool fired_ = false;
  std::optional<std::int64_t> unmatched_since_ns_;
};

// A service's CutOffTimer on its DDS readers and writers. A Fast DDS 2.9
// participant keeps the interfaces it had at creation: after `docker network
// disconnect` + `connect` nobody rediscovers it, so the service leaves with
// kExitCutOff and a restart policy (compose restart: on-failure) starts a
// fresh participant that joins (docs/distributed-rig.md, known limits).
class CutOffWatch {
 public:
  CutOffWatch(const config::RigTiming& timing, const char* service);
  // The loop inputs and outputs to judge; they must outlive every ok() call.
  void input(const Subscription& reader) { inputs_.push_back(&reader); }
  template <class T>
  void output(const Publisher<T>& writer) {
    outputs_.push_back([&writer] { return writer.matched_readers(); });
  }
  // Call from the service's loop: false, after logging why, once the service
  // has been cut off for exit_when_cut_off_s; it should then deactivate and
  // return kExitCutOff.
  bool ok(std::int64_t now_ns);
  // "every input and output has been unmatched for 5.0 s (network cut?)".
  const std::string& what() const { return what_; }

 private:
  const char* service_;
  double limit_s_;
  CutOffTimer timer_;
  std::vector<const Subscription*> inputs_;
  std::vector<std::function<int()>> outputs_;
  std::vector<int> in_counts_, out_counts_;
  std::string what_;
};

// Runs `body` every `period` until a stop signal, the wall-clock limit, or
// body returning false. Returns true when stopped from outside.
bool run_until_stopped(std::chrono::nanoseconds period, double duration_s,
                       const std::function<bool(std::int64_t now_ns)>& body);

// The common main: CLI parsing, configure, then `service` (activate, run,
// deactivate), mapping failures to the exit codes above with a one-line
// message naming the service.
int service_main(const char* name, int argc, char** argv, bool with_trace, bool with_law,
                 const std::function<int(const ServiceOptions&, const ServiceConfig&)>& service);

// Log lines: "ehs-plant: <text>" on stderr.
void log_line(const char* service, const std::string& text);

}  // namespace ehs::services
