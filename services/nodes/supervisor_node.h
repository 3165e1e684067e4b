#pragma once
// ehs-supervisor's node: moves samples between the topics and the pure
// supervisor/rig_supervisor.h (pairing, start, miss and stall handling, stop;
// read that header for the behaviour). msg::ValveRequest, msg::SensorSample,
// msg::FilteredState and msg::ModeCommand in; msg::ValveCommand, msg::SupervisorStatus and
// msg::ModeAck out. Here only: the arrival verdicts of each input topic
// (TopicMonitor), the conversions, the message size limits. No DDS; time is
// an argument.

#include <cstdint>
#include <mutex>
#include <string>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_topics.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/publisher.h"
#include "services/timing/topic_monitor.h"
#include "supervisor/rig_supervisor.h"

namespace ehs::services {

using SupervisorStart = supervisor::RigStart;

class SupervisorNode : private supervisor::RigOutputs {
 public:
  // Throws config::ConfigError for a bad SupervisorConfig in the scenario.
  SupervisorNode(const config::Scenario& scenario, const LoopSettings& settings,
                 Publisher<msg::ValveCommand>& commands, Publisher<msg::SupervisorStatus>& status,
                 SupervisorStart start = SupervisorStart::kAutoRun,
                 Publisher<msg::ModeAck>* acks = nullptr,
                 double auto_run_join_window_s = config::RigTiming().auto_run_join_window_s());

  void on_request(const msg::ValveRequest& m, std::int64_t now_ns);
  void on_sensor(const msg::SensorSample& m, std::int64_t now_ns);
  // From DDS readers: only the paired writer's samples are applied
  // (services/timing/writer_pairing.h); the others are counted as foreign.
  void on_request(const msg::ValveRequest& m, const SampleOrigin& from, std::int64_t now_ns);
  void on_sensor(const msg::SensorSample& m, const SampleOrigin& from, std::int64_t now_ns);
  void on_request_writer_gone(const WriterId& w, std::int64_t now_ns);
  void on_sensor_writer_gone(const WriterId& w, std::int64_t now_ns);
  // The filter's output: the loop watchdog's sign that the filter is there.
  void on_filtered(const msg::FilteredState& m, std::int64_t now_ns);
  void on_filtered(const msg::FilteredState& m, const SampleOrigin& from, std::int64_t now_ns);
  void on_filtered_writer_gone(const WriterId& w, std::int64_t now_ns);
  void on_command(const msg::ModeCommand& m, std::int64_t now_ns);
  // From the DDS reader: the sending participant goes into the fault history.
  void on_command(const msg::ModeCommand& m, const SampleOrigin& from, std::int64_t now_ns);
  void on_request_liveliness(const SampleOrigin& writer, bool alive, std::int64_t now_ns);
  void on_request_deadline(std::uint64_t total, std::int64_t now_ns);
  // RigSupervisor::poll: the loop watchdog (plant, filter lost), the lockstep
  // stall watchdog and idle command handling.
  void poll(std::int64_t now_ns);
  // Deactivate: the valve to null with the given reason, answered on the newest sample.
  void enter_safe_state(const std::string& reason, std::int64_t now_ns);
  void publish_status(std::int64_t now_ns);

  bool safe_state() const;
  std::string fault_reason() const;
  supervisor::Mode mode() const;
  std::string mode_reason() const;
  bool received_any() const;
  // Both the sensor samples and the valve requests have delivered.
  bool received_loop_inputs() const;
  msg::TimingStats request_stats(std::int64_t now_ns, bool final_report) const;
  msg::TimingStats sensor_stats(std::int64_t now_ns, bool final_report) const;

 private:
  // supervisor::RigOutputs: called by rig_ with mu_ held.
  void command(const supervisor::RigValveCommand& c, std::int64_t now_ns) override;
  void status_changed(std::int64_t now_ns) override;
  void ack(const supervisor::RigAck& a, std::int64_t now_ns) override;

  Publisher<msg::ValveCommand>& commands_;
  Publisher<msg::SupervisorStatus>& status_;
  Publisher<msg::ModeAck>* acks_;

  mutable std::mutex mu_;
  supervisor::RigSupervisor rig_;
  TopicMonitor requests_;
  TopicMonitor sensors_;
  TopicMonitor filtered_;  // the loop watchdog hears only the filter, on this run's sequence
};

}  // namespace ehs::services
