// floor_ring: the middleware's own floor under the rig (rig_bench --floor).
//
// The same four processes, topics, types, QoS profiles and transport as the
// rig, in the same ring (sensor -> filter -> controller -> supervisor ->
// plant), with no work in them: each relay forwards the stamp of the sample
// it received. Participants are built from the same rig file by the same
// DdsParticipant, under the services' own names, so the rig file's
// transport, realtime_priority, cpu_affinity and cpu_wakeup_latency_us apply
// to the floor exactly as to the rig. The floor plant publishes sample k+1
// when the command for k arrives (lockstep) or on the wall clock every T
// (real time), and judges the command arrivals with the rig plant's own
// TopicMonitor, so its figures print in the same lines as ehs-plant's.
//
// What the floor leaves out is what the rig adds: the plant model, the
// filter, the control law, the supervisor's logic, traces, state topics.
//
//   floor_ring plant|filter|controller|supervisor [the services' options:
//              --scenario FILE --rig FILE --domain N --duration S ...]

#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "services/app/exit_codes.h"
#include "services/app/log_line.h"
#include "services/app/realtime_priority.h"
#include "services/app/rig_config.h"
#include "services/app/service_loop.h"
#include "services/app/service_main.h"
#include "services/app/stop_signal.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/dds_participant.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

// The services' housekeeping period (liveliness assertion, stop check):
// services/main/ehs_filter_main.cpp kPoll.
constexpr std::chrono::milliseconds kHousekeeping{10};
// How often the lockstep plant checks for a re-send, as ehs-plant does.
constexpr std::chrono::microseconds kLockstepPoll{500};

double elapsed_s(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

bool out_of_time(const ServiceOptions& o, std::chrono::steady_clock::time_point start) {
  return stop_requested() || (o.duration_s > 0 && elapsed_s(start) >= o.duration_s);
}

// Under DDS-Security, while waiting for its first input: a rig process
// whose handshake with this one never finished, judged and said as the
// services' loop does (app/service_loop.h); the floor then exits with
// kExitHandshakeStalled so that rig_bench starts it again.
bool handshake_stalled(const DdsParticipant& dds, double timeout_s) {
  const std::vector<std::string> stalled = dds.stalled_handshakes(wall_clock_ns());
  if (stalled.empty()) return false;
  log_line(dds.name().c_str(),
           handshake_stalled_text(stalled, timeout_s));
  return true;
}

// A relay: every sample of In is answered with an Out carrying its stamp.
// Runs until its input writer is gone after having been matched (the plant
// finished), a stop signal or the wall-clock limit.
template <class In, class Out>
int run_relay(const ServiceOptions& o, double handshake_timeout_s, DdsParticipant& dds,
              const char* in_topic, TopicKind in_kind,
              const char* out_topic, TopicKind out_kind) {
  auto out = dds.publisher<Out>(out_topic, out_kind);
  std::mutex mu;
  int writers = 0;
  bool matched_once = false;
  ReaderEvents ev;
  ev.on_matched = [&](int n, std::int64_t) {
    std::lock_guard<std::mutex> lock(mu);
    writers = n;
    matched_once = matched_once || n > 0;
  };
  auto in = dds.subscribe<In>(
      in_topic, in_kind,
      [&out](const In& m, std::int64_t now) {
        Out answer;
        answer.stamp(m.stamp());
        answer.stamp().publish_time_ns(now);
        out->publish(answer);
      },
      ev);
  const auto start = std::chrono::steady_clock::now();
  while (!out_of_time(o, start)) {
    dds.assert_liveliness();
    bool waiting = false;
    {
      std::lock_guard<std::mutex> lock(mu);
      if (matched_once && writers == 0) break;
      waiting = !matched_once;
    }
    if (waiting && handshake_stalled(dds, handshake_timeout_s)) return kExitHandshakeStalled;
    std::this_thread::sleep_for(kHousekeeping);
  }
  return kExitOk;
}

// The supervisor's place: forwards requests as commands; subscribes to the
// sensor samples too, as ehs-supervisor does, and ignores them.
int run_supervisor(const ServiceOptions& o, double handshake_timeout_s, DdsParticipant& dds) {
  auto sensors = dds.subscribe<msg::SensorSample>(topics::kSensorSample, TopicKind::kLoop,
                                                  [](const msg::SensorSample&, std::int64_t) {});
  return run_relay<msg::ValveRequest, msg::ValveCommand>(
      o, handshake_timeout_s, dds, topics::kValveRequest, TopicKind::kLoopRequest,
      topics::kValveCommand, TopicKind::kLoop);
}

// The plant's place: publishes the samples and judges the commands.
class FloorPlant {
 public:
  FloorPlant(const LoopSettings& s, Publisher<msg::SensorSample>& out)
      : s_(s), out_(out), monitor_(topics::kValveCommand, s.thresholds, s.watchdog_ns) {}

  void publish(std::uint64_t k, std::int64_t now_ns) {
    msg::SensorSample m;
    m.stamp().seq(k);
    m.stamp().sample_time_s(static_cast<double>(k) * s_.sample_time_s);
    m.stamp().origin_time_ns(now_ns);
    m.stamp().publish_time_ns(now_ns);
    out_.publish(m);
    last_publish_ns_ = now_ns;
  }

  void on_command(const msg::ValveCommand& cmd, std::int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mu_);
    monitor_.on_sample(cmd.stamp(), now_ns);
    if (cmd.stamp().seq() != k_) return;
    if (!primed_) first_k_ = k_;  // counted from sample 0's command, as ehs-plant counts
    primed_ = true;
    if (!s_.lockstep) return;
    ++k_;
    if (k_ < s_.steps) publish(k_, now_ns);
  }

  // Lockstep, and real time before the first command: re-send the pending sample.
  void poll(std::int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mu_);
    if ((s_.lockstep || !primed_) && k_ < s_.steps && now_ns - last_publish_ns_ >= s_.resend_ns) {
      publish(k_, now_ns);
    }
  }

  // Real time: sample due_k is due; skipped periods are overruns, never a burst.
  void tick(std::uint64_t due_k, std::int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mu_);
    if (due_k <= k_) return;
    if (due_k - k_ > 1) monitor_.add_overruns(due_k - k_ - 1);
    k_ = due_k;
    if (k_ < s_.steps) publish(k_, now_ns);
  }

  bool primed() const {
    std::lock_guard<std::mutex> lock(mu_);
    return primed_;
  }
  bool finished() const {
    std::lock_guard<std::mutex> lock(mu_);
    return k_ >= s_.steps;
  }
  // Samples stepped since the handshake's command arrived.
  std::uint64_t stepped() const {
    std::lock_guard<std::mutex> lock(mu_);
    return k_ - first_k_;
  }
  msg::TimingStats stats(std::int64_t now_ns) const {
    std::lock_guard<std::mutex> lock(mu_);
    return monitor_.report(topics::kServicePlant, now_ns, true);
  }

 private:
  const LoopSettings s_;
  Publisher<msg::SensorSample>& out_;
  mutable std::mutex mu_;
  TopicMonitor monitor_;
  std::uint64_t k_ = 0;
  std::uint64_t first_k_ = 0;
  bool primed_ = false;
  std::int64_t last_publish_ns_ = 0;
};

int run_plant(const ServiceOptions& o, double handshake_timeout_s, const LoopSettings& s,
              DdsParticipant& dds) {
  auto out = dds.publisher<msg::SensorSample>(topics::kSensorSample, TopicKind::kLoop);
  FloorPlant plant(s, *out);
  auto commands = dds.subscribe<msg::ValveCommand>(
      topics::kValveCommand, TopicKind::kLoop,
      [&plant](const msg::ValveCommand& m, std::int64_t now) { plant.on_command(m, now); });
  const auto start = std::chrono::steady_clock::now();
  // Start-up handshake on sample 0 (the whole ring is up), as ehs-plant.
  while (!plant.primed()) {
    if (out_of_time(o, start)) return kExitOk;
    if (handshake_stalled(dds, handshake_timeout_s)) return kExitHandshakeStalled;
    if (elapsed_s(start) > static_cast<double>(s.startup_ns) * 1e-9) {
      log_line(topics::kServicePlant, "no ehs/valve_command for sample 0");
      return kExitStartupTimeout;
    }
    plant.poll(wall_clock_ns());
    std::this_thread::sleep_for(kLockstepPoll);
  }
  const auto loop_start = std::chrono::steady_clock::now();
  auto next_housekeeping = loop_start;
  if (s.lockstep) {
    while (!plant.finished() && !out_of_time(o, start)) {
      plant.poll(wall_clock_ns());
      if (std::chrono::steady_clock::now() >= next_housekeeping) {
        dds.assert_liveliness();
        next_housekeeping += kHousekeeping;
      }
      std::this_thread::sleep_for(kLockstepPoll);
    }
  } else {
    const auto period = std::chrono::nanoseconds(s.period_ns);
    std::uint64_t due = 1;
    while (!plant.finished() && !out_of_time(o, start)) {
      std::this_thread::sleep_until(loop_start + period * due);
      const auto actual = static_cast<std::uint64_t>((std::chrono::steady_clock::now() - loop_start) / period);
      due = actual > due ? actual : due;
      plant.tick(due, wall_clock_ns());
      dds.assert_liveliness();
      ++due;
    }
  }
  const double loop_s = elapsed_s(loop_start);
  const std::uint64_t stepped = plant.stepped();
  char rate[160];
  std::snprintf(rate, sizeof rate,
                "stepped %llu samples in %.3f s after the start-up handshake (%.0f samples/s)",
                static_cast<unsigned long long>(stepped), loop_s,
                loop_s > 0 ? static_cast<double>(stepped) / loop_s : 0.0);
  log_line(topics::kServicePlant, rate);
  log_line(topics::kServicePlant, describe(plant.stats(wall_clock_ns())));
  commands.reset();
  return kExitOk;
}

const char* service_of(const std::string& role) {
  if (role == "plant") return topics::kServicePlant;
  if (role == "filter") return topics::kServiceFilter;
  if (role == "controller") return topics::kServiceController;
  if (role == "supervisor") return topics::kServiceSupervisor;
  return nullptr;
}

// After service_main's configure and start-up steps (the services' own).
int run_role(const std::string& role, const ServiceOptions& o, const ServiceConfig& c) {
  if (c.rig.security().enabled()) {  // rig_bench --secure: the floor under the rig's security
    log_line(service_of(role),
             "DDS-Security on, protection " +
                 config::RigSecurity::Protection_Name(c.rig.security().protection()));
  }
  DdsParticipant dds(c.rig, c.qos_file, service_of(role));
  raise_loop_thread_priority(c.rig, service_of(role));  // before the readers, as the services
  const double handshake_timeout_s = c.rig.security().handshake_timeout_s();
  if (role == "plant") return run_plant(o, handshake_timeout_s, c.settings, dds);
  if (role == "filter") {
    return run_relay<msg::SensorSample, msg::FilteredState>(
        o, handshake_timeout_s, dds, topics::kSensorSample, TopicKind::kLoop,
        topics::kFilteredState, TopicKind::kLoop);
  }
  if (role == "controller") {
    return run_relay<msg::FilteredState, msg::ValveRequest>(
        o, handshake_timeout_s, dds, topics::kFilteredState, TopicKind::kLoop,
        topics::kValveRequest, TopicKind::kLoopRequest);
  }
  return run_supervisor(o, handshake_timeout_s, dds);
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  const std::string role = argc > 1 ? argv[1] : "";
  const char* service = ehs::services::service_of(role);
  if (service == nullptr) {
    std::fprintf(stderr,
                 "usage: floor_ring plant|filter|controller|supervisor [the services' options]\n"
                 "floor_ring: unknown role \"%s\"\n", role.c_str());
    return ehs::services::kExitConfig;
  }
  ehs::services::ServiceProgram p;
  p.name = service;
  p.run = [&role](const ehs::services::ServiceOptions& o, const ehs::services::ServiceConfig& c) {
    return ehs::services::run_role(role, o, c);
  };
  return ehs::services::service_main(p, argc - 1, argv + 1);
}
