// ehs-plant: the simulated actuator and its sensors (or, in a real rig, the
// I/O driver in its place). Publishes ehs/sensor_sample, applies
// ehs/valve_command; lockstep or real time by the rig config.
//
//   ehs-plant --scenario FILE [--rig FILE] [--domain N] [--trace-out FILE] [--hold-start]

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <thread>

#include "services/app/log_line.h"
#include "services/app/realtime_priority.h"
#include "services/app/rig_config.h"
#include "services/app/service_loop.h"
#include "services/app/service_main.h"
#include "services/app/start_gate.h"
#include "services/app/stop_signal.h"
#include "services/app/trace_files.h"
#include "services/nodes/plant_node.h"
#include "services/pubsub/node_input.h"
#include "services/timing/run_epoch.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServicePlant;
// How often the plant checks, during its start-up, whether its readers are matched and its go came.
constexpr std::chrono::microseconds kStartUpPoll{500};

enum class StartWait { kDone, kTimedOut, kHandshakeStalled };

// Waits, before sample 0, until `done()` (or a stop) within the start-up
// timeout. A DDS-Security handshake of this plant that stalls meanwhile ends
// the wait: the service loop then ends on it (exit 7) and ehs-rig starts the
// rig again. Unwatched, a held plant whose handshake with the recorder had
// stalled waited for a go that never came, and the run failed on the
// services' start-up timeout instead.
StartWait wait_at_start(const DdsParticipant& dds, const ServiceConfig& c, std::int64_t t_activate,
                        const std::function<bool()>& done) {
  for (;;) {
    if (done() || stop_requested()) return StartWait::kDone;
    const std::int64_t now = wall_clock_ns();
    if (now - t_activate > c.settings.startup_ns) return StartWait::kTimedOut;
    if (!dds.stalled_handshakes(now).empty()) return StartWait::kHandshakeStalled;
    std::this_thread::sleep_for(kStartUpPoll);
  }
}

// Lockstep: sample 0 waits for the readers the rig config asks for (a
// recorder must not miss the start); held (--hold-start), for ehs-rig's go
// as well (start_gate.h). False when a handshake stalled.
bool wait_before_sample_zero(const DdsParticipant& dds, const Publisher<msg::SensorSample>& out,
                             const ServiceConfig& c, std::int64_t t_activate, bool hold_start) {
  const int min_readers = static_cast<int>(c.rig.timing().min_sensor_readers());
  StartWait w = wait_at_start(dds, c, t_activate, [&] {
    return !c.settings.lockstep || out.matched_readers() >= min_readers;
  });
  if (w == StartWait::kDone && hold_start) {
    w = wait_at_start(dds, c, t_activate, start_released);
    if (w == StartWait::kTimedOut) {
      log_line(kName, "no go within the start-up timeout (--hold-start): starting without it");
    }
  }
  return w != StartWait::kHandshakeStalled;
}

void log_rate(std::uint64_t stepped, double loop_s) {
  char rate[160];
  std::snprintf(rate, sizeof rate,
                "stepped %llu samples in %.3f s after the start-up handshake (%.0f samples/s)",
                static_cast<unsigned long long>(stepped), loop_s,
                loop_s > 0 ? static_cast<double>(stepped) / loop_s : 0.0);
  log_line(kName, rate);
}

int run_plant(const ServiceOptions& o, const ServiceConfig& c, bool hold_start) {
  const LoopSettings& s = c.settings;
  // activate
  const std::int64_t t_activate = wall_clock_ns();
  if (hold_start) install_start_gate();  // before the domain hears this plant
  DdsParticipant dds(c.rig, c.qos_file, kName);
  raise_loop_thread_priority(c.rig, kName);  // before the readers (realtime_priority.h)
  ServiceReporter report(dds, kName, o.health_file);
  auto sensor_out = dds.publisher<msg::SensorSample>(topics::kSensorSample, TopicKind::kLoop);
  PlantNode node(c.scenario, s, *sensor_out, plant_run_id(t_activate));
  // The trace is queued as the plant steps and written by a thread of its own
  // (constant memory over any run length, no formatting inside the period);
  // without --trace-out nothing is kept.
  std::unique_ptr<QueuedPlantTrace> trace;
  if (!o.trace_out.empty()) trace = std::make_unique<QueuedPlantTrace>(o.trace_out);
  node.set_trace_sink(trace ? std::function<void(const PlantTraceRow&)>(
                                  [&trace](const PlantTraceRow& r) { trace->append(r); })
                            : nullptr);
  auto commands = subscribe_node_input<msg::ValveCommand>(
      dds, topics::kValveCommand, TopicKind::kLoop, node,
      {&PlantNode::on_command, &PlantNode::on_command_liveliness, &PlantNode::on_command_deadline,
       &PlantNode::on_command_writer_gone});
  report.state(msg::LIFECYCLE_ACTIVE, s.lockstep ? "lockstep" : "real time");

  // run: the start-up handshake on sample 0 (both clocks), then lockstep
  // polls for the answers, real time ticks on the loop's period (a skipped
  // period is integrated by PlantNode::tick, never burst).
  if (wait_before_sample_zero(dds, *sensor_out, c, t_activate, hold_start)) {
    node.start(wall_clock_ns());
  }
  // The loop tick at which this loop first saw the node primed: real-time
  // sample k is due primed_tick + k. Seen here, not asked of the node: the
  // command that primes it arrives on a DDS thread, between two ticks, and a
  // primed_tick left at 0 made the first tick owe every period of the
  // start-up handshake (80-160 "overruns" and as many samples skipped at the
  // start of every real-time run).
  bool primed_seen = false;
  std::uint64_t primed_tick = 0;
  CutOffWatch no_cut_off(config::RigTiming(), kName);  // the plant runs the scenario to its end
  ServiceLoopHooks hooks;
  hooks.activated_ns = t_activate;
  hooks.received_any = [&node] { return node.primed() || node.finished(); };
  hooks.finished = [&node] { return node.finished(); };
  hooks.poll = [&](std::int64_t now, std::uint64_t tick) {
    if (!primed_seen) {
      node.poll(now);
      if (!node.primed()) return;
      primed_seen = true;
      primed_tick = tick;
    } else if (s.lockstep) {
      node.poll(now);
    } else {
      node.tick(tick - primed_tick, now);
    }
  };
  hooks.publish_stats = [&](std::int64_t now) { report.stats(node.stats(now, false)); };
  const auto period = std::chrono::nanoseconds(s.lockstep ? s.lockstep_poll_ns : s.period_ns);
  const LoopEnd end = run_service_loop(dds, o, c, no_cut_off, period, hooks);

  // deactivate: the plant has no command any more; record and report.
  const std::string waiting = " (readers of ehs/sensor_sample matched: " +
                              std::to_string(sensor_out->matched_readers()) +
                              ", writers of ehs/valve_command matched: " +
                              std::to_string(commands->matched_writers()) + ")";
  commands.reset();
  if (end != LoopEnd::kStartupTimeout && node.primed()) {
    // From the command for sample 0 (lockstep steps on DDS threads, often
    // before this loop sees the node primed), as floor_ring counts.
    // To the last step, not to this loop's next look (lockstep_poll_ns later).
    const std::int64_t end_ns = node.finished() ? node.finished_ns() : wall_clock_ns();
    log_rate(node.current_sample(), static_cast<double>(end_ns - node.primed_ns()) * 1e-9);
  }
  const msg::TimingStats final_stats = node.stats(wall_clock_ns(), true);
  report.stats(final_stats);
  if (trace) trace->close();
  return finish_service(kName, report, end, "ehs/valve_command for sample 0", c, final_stats,
                        no_cut_off, end == LoopEnd::kFinished ? "scenario complete" : "stopped",
                        waiting);
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  namespace svc = ehs::services;
  svc::ServiceProgram p;
  p.name = svc::topics::kServicePlant;
  p.options.trace = true;
  bool hold_start = false;
  p.add_options = [&hold_start](CLI::App& app) {
    app.add_flag("--hold-start", hold_start,
                 "Publish sample 0 only after SIGUSR1 (ehs-rig's go, once its recorder has "
                 "matched this plant's sensor writer)");
  };
  p.run = [&hold_start](const svc::ServiceOptions& o, const svc::ServiceConfig& c) {
    return svc::run_plant(o, c, hold_start);
  };
  return svc::service_main(p, argc, argv);
}
