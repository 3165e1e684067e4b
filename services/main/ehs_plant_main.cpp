// ehs-plant: the simulated actuator and its sensors (or, in a real rig, the
// I/O driver in its place). Publishes ehs/sensor_sample, applies
// ehs/valve_command; lockstep or real time by the rig config.
//
//   ehs-plant --scenario FILE [--rig FILE] [--domain N] [--trace-out FILE]

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <thread>

#include "services/app/rig_config.h"
#include "services/app/service_shell.h"
#include "services/app/trace_files.h"
#include "services/nodes/plant_node.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"
#include "services/timing/topic_monitor.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServicePlant;
// How often the lockstep plant checks for a re-send (the re-send period itself is config).
constexpr std::chrono::microseconds kLockstepPoll{500};

int run_plant(const ServiceOptions& o, const ServiceConfig& c) {
  const LoopSettings& s = c.settings;
  // activate
  DdsParticipant dds(c.rig, c.qos_file, kName);
  raise_loop_thread_priority(c.rig, kName);  // before the readers (service_shell.h)
  ServiceReporter report(dds, kName);
  auto sensor_out = dds.publisher<msg::SensorSample>(topics::kSensorSample, TopicKind::kLoop);
  PlantNode node(c.scenario, s, *sensor_out);
  // The trace is queued as the plant steps and written by a thread of its own
  // (constant memory over any run length, no formatting inside the period);
  // without --trace-out nothing is kept.
  std::unique_ptr<QueuedPlantTrace> trace;
  if (!o.trace_out.empty()) trace = std::make_unique<QueuedPlantTrace>(o.trace_out);
  node.set_trace_sink(trace ? std::function<void(const PlantTraceRow&)>(
                                  [&trace](const PlantTraceRow& r) { trace->append(r); })
                            : nullptr);
  ReaderEvents ev;
  ev.on_liveliness = [&node](bool alive, std::int64_t now) { node.on_command_liveliness(alive, now); };
  ev.on_deadline_missed = [&node](std::uint64_t n, std::int64_t now) {
    node.on_command_deadline(n, now);
  };
  auto commands = dds.subscribe<msg::ValveCommand>(
      topics::kValveCommand, TopicKind::kLoop,
      [&node](const msg::ValveCommand& m, std::int64_t now) { node.on_command(m, now); }, ev);
  report.state(msg::LIFECYCLE_ACTIVE, s.lockstep ? "lockstep" : "real time");

  // run: start-up handshake on sample 0 (both clocks), once the readers the
  // rig config asks for are matched (a recorder must not miss the start).
  const std::int64_t t_activate = wall_clock_ns();
  const int min_readers = static_cast<int>(c.rig.timing().min_sensor_readers());
  while (s.lockstep && sensor_out->matched_readers() < min_readers && !stop_requested() &&
         wall_clock_ns() - t_activate <= s.startup_ns) {
    std::this_thread::sleep_for(kLockstepPoll);
  }
  node.start(wall_clock_ns());
  std::int64_t next_stats = t_activate + to_ns(c.rig.timing().stats_period_s());
  bool stopped = false;
  int result = kExitOk;
  auto housekeeping = [&](std::int64_t now) {
    dds.assert_liveliness();
    if (now >= next_stats) {
      report.stats(node.stats(now, false));
      next_stats = now + to_ns(c.rig.timing().stats_period_s());
    }
  };
  const auto wall_start = std::chrono::steady_clock::now();
  auto out_of_time = [&] {
    return o.duration_s > 0 &&
           std::chrono::steady_clock::now() - wall_start >= std::chrono::duration<double>(o.duration_s);
  };
  while (!node.primed() && !node.finished()) {
    if (stop_requested() || out_of_time()) {
      stopped = true;
      break;
    }
    const std::int64_t now = wall_clock_ns();
    if (now - t_activate > s.startup_ns) {
      const std::string what = "no ehs/valve_command for sample 0 within " +
                               seconds_text(c.rig.timing().startup_timeout_s()) +
                               " (readers of ehs/sensor_sample matched: " +
                               std::to_string(sensor_out->matched_readers()) +
                               ", writers of ehs/valve_command matched: " +
                               std::to_string(commands->matched_writers()) + ")";
      log_line(kName, what);
      report.state(msg::LIFECYCLE_FAILED, what);
      return kExitStartupTimeout;
    }
    node.poll(now);
    std::this_thread::sleep_for(kLockstepPoll);
  }
  const auto loop_start = std::chrono::steady_clock::now();
  const std::uint64_t first_sample = node.current_sample();
  if (s.lockstep) {
    while (!stopped && !node.finished()) {
      if (stop_requested() || out_of_time()) {
        stopped = true;
        break;
      }
      const std::int64_t now = wall_clock_ns();
      node.poll(now);
      housekeeping(now);
      std::this_thread::sleep_for(kLockstepPoll);
    }
  } else if (!stopped) {
    // Real time: ticks on the steady clock; after an overrun, skip to the
    // current period (PlantNode integrates the skipped ones), never burst.
    const auto period = std::chrono::nanoseconds(s.period_ns);
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t due = 1;
    while (!node.finished()) {
      if (stop_requested() || out_of_time()) {
        stopped = true;
        break;
      }
      std::this_thread::sleep_until(t0 + period * due);
      const auto elapsed = std::chrono::steady_clock::now() - t0;
      const auto actual = static_cast<std::uint64_t>(elapsed / period);
      due = actual > due ? actual : due;
      const std::int64_t now = wall_clock_ns();
      node.tick(due, now);
      housekeeping(now);
      ++due;
    }
  }

  // deactivate: the plant has no command any more; record and report.
  commands.reset();
  const double loop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  const std::uint64_t stepped = node.current_sample() - first_sample;
  char rate[160];
  std::snprintf(rate, sizeof rate, "stepped %llu samples in %.3f s after the start-up handshake (%.0f samples/s)",
                static_cast<unsigned long long>(stepped), loop_s,
                loop_s > 0 ? static_cast<double>(stepped) / loop_s : 0.0);
  log_line(kName, rate);
  const std::int64_t now = wall_clock_ns();
  const msg::TimingStats final_stats = node.stats(now, true);
  report.stats(final_stats);
  log_line(kName, describe(final_stats));
  if (trace) trace->close();
  if (node.finished()) {
    report.state(msg::LIFECYCLE_FINISHED, "scenario complete");
  } else {
    report.state(msg::LIFECYCLE_INACTIVE, stopped ? "stopped" : "");
  }
  return result;
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  return ehs::services::service_main(ehs::services::topics::kServicePlant, argc, argv, true, false,
                                     ehs::services::run_plant);
}
