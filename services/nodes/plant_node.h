#pragma once
// Loop logic of ehs-plant: the simulated actuator and its sensors behind the
// topics a real rig's I/O driver would have (publishes msg::SensorSample,
// applies msg::ValveCommand). No DDS here; time is an argument.
//
// Lockstep: start() publishes sample 0; the command answering sample k
// advances the plant one period (plant.step(u, T), sim/closed_loop.h order)
// and publishes sample k+1. poll() re-sends the pending sample after
// lockstep_resend_s (start-up, a late joiner, a best-effort loss).
//
// Real time: the same start-up handshake for sample 0 (proves the whole chain
// is up), then tick() at every wall-clock period applies the newest valid
// command (fresh if it answers the current sample, else held), steps and
// publishes the next sample. After an overrun the missed periods are
// integrated with the held command and their samples are skipped, never sent
// in a burst. Like a valve driver's own watchdog, the plant nulls the valve
// after max_held_commands held periods or when the command writer loses its
// liveliness.
//
// Run id: every sensor sample carries run_id (SampleStamp.run_id), drawn once
// when the process starts (services/timing/run_epoch.h plant_run_id), so a
// restarted plant, at seq 0 again, is a new run to every consumer. Commands
// are applied only when they answer a sample of this run.

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "controller/control_output.h"
#include "idl/ehs_config.pb.h"
#include "idl/ehs_topics.h"
#include "plant_sim/hydraulic_plant.h"
#include "plant_sim/sensor_model.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/publisher.h"
#include "services/timing/topic_monitor.h"

namespace ehs::services {

// What the plant knows about one sample, for the run's trace and metrics.
struct PlantTraceRow {
  std::uint64_t k = 0;
  double t = 0.0;
  plant::PlantState truth;      // at t_k, before the step
  double load_force_n = 0.0;
  double true_xb3 = 0.0;
  plant::SensorSample sensor;
  double u_applied_ma = 0.0;    // held over [t_k, t_k + T)
  std::uint32_t source = 0;     // msg::CommandSource of the applied command
  bool fresh = false;           // the command answered sample k
  bool published = true;        // false for samples skipped after an overrun
};

class PlantNode {
 public:
  PlantNode(const config::Scenario& scenario, const LoopSettings& settings,
            Publisher<msg::SensorSample>& sensor_out, std::uint64_t run_id = 0);

  void start(std::int64_t now_ns);
  void on_command(const msg::ValveCommand& cmd, std::int64_t now_ns);
  // From a DDS reader: only the paired writer's (the supervisor's) commands
  // are applied; a stranger's are counted as foreign and never reach the valve.
  void on_command(const msg::ValveCommand& cmd, const SampleOrigin& from, std::int64_t now_ns);
  void on_command_writer_gone(const WriterId& w, std::int64_t now_ns);
  void on_command_liveliness(const SampleOrigin& writer, bool alive, std::int64_t now_ns);
  void on_command_deadline(std::uint64_t total, std::int64_t now_ns);
  // Lockstep re-send; returns true while sample 0 still waits for its command.
  bool poll(std::int64_t now_ns);
  // Real time: the wall clock says sample `due_k` is due now.
  void tick(std::uint64_t due_k, std::int64_t now_ns);

  bool primed() const;    // the command for sample 0 arrived
  std::int64_t primed_ns() const;  // when it arrived (0 before)
  bool finished() const;  // every sample of the scenario was stepped
  std::int64_t finished_ns() const;  // when the last one was (0 before)
  std::uint64_t current_sample() const;
  // Rows in memory (the default; tests) or, once a sink is set, handed to it
  // as each sample is stepped (ehs-plant streams them to its trace file, so
  // a long run does not grow the process). An empty sink discards them.
  std::vector<PlantTraceRow> take_trace();
  void set_trace_sink(std::function<void(const PlantTraceRow&)> sink);
  msg::TimingStats stats(std::int64_t now_ns, bool final_report) const;

 private:
  void publish_current(std::int64_t now_ns);
  void step_with(double u_ma, std::uint32_t source, bool fresh, bool published,
                 std::int64_t now_ns);

  const LoopSettings settings_;
  const std::uint64_t run_id_;
  Publisher<msg::SensorSample>& out_;
  plant::HydraulicPlant plant_;
  plant::SensorModel sensors_;

  mutable std::mutex mu_;
  std::uint64_t k_ = 0;
  bool started_ = false;
  bool primed_ = false;
  std::int64_t primed_ns_ = 0;
  bool finished_ = false;
  std::int64_t finished_ns_ = 0;
  plant::SensorSample current_;      // sample k, drawn once (the noise sequence is part of the result)
  msg::SensorSample current_msg_;    // as published (re-sends repeat it)
  std::int64_t last_publish_ns_ = 0;
  std::optional<msg::ValveCommand> newest_;  // real time: newest valid command
  double held_u_ma_ = 0.0;
  std::uint32_t held_source_ = msg::COMMAND_SAFE_NULL;
  std::optional<std::uint64_t> applied_seq_;  // seq of the command held
  std::uint32_t consecutive_held_ = 0;        // periods without a fresh command
  bool command_alive_ = true;
  TopicMonitor monitor_;
  std::vector<PlantTraceRow> trace_;
  bool trace_to_sink_ = false;
  std::function<void(const PlantTraceRow&)> trace_sink_;
};

}  // namespace ehs::services
