#pragma once
// Loop logic of ehs-supervisor: the last writer before the valve. Runs the
// supervisor/ library (ehs::supervisor::Supervisor: mode machine, limiters,
// safe state, miss policy) behind the topics. msg::ValveRequest,
// msg::SensorSample and msg::ModeCommand in; msg::ValveCommand,
// msg::SupervisorStatus and msg::ModeAck out. No DDS; time is an argument.
//
// One Supervisor step per plant sample, never two (docs/supervisor.md,
// "In the rig"):
//   - the request for the newest sensor sample k steps it with measurement k
//     and request {u, seq=k, t_k}: exactly what ehs-sim does each sample;
//   - lockstep: a request ahead of its sensor sample waits for it; a re-sent
//     sample or request that was already stepped is answered from the cache;
//   - real time: a sample that got no usable request is stepped without one
//     (a miss) when the next sample arrives, and a safe or idle answer is sent
//     for that next sample (a held request needs no message: the plant holds);
//   - the controller is lost (DDS liveliness, or lockstep: a sample waited
//     lockstep_stall_timeout_s): the pending sample is stepped at once with
//     controller_alive = false and from then on every sensor sample is
//     stepped on arrival, so a lockstep rig keeps moving with the valve safe.
// Auto-run (RigConfig.supervisor_auto_run): Supervisor::auto_run(law of the
// first request) before its step, RUNNING as ehs-sim, when this supervisor
// saw the run from its start (its first sensor sample within
// RigTiming.auto_run_join_window_s of t = 0, supervisor/run_join.h). A
// supervisor whose first sample is later (restarted, started into a running
// rig) goes INIT -> STANDBY on that sample ("joined a running loop at t=...;
// arm and start with ehsctl") and is operated from then on. Operated: INIT ->
// STANDBY and the operator's commands; the first request's law is recorded as
// the active one.
// Mode commands are queued and each is handled by the next step (or by
// poll() when no sample has been stepped for kIdleCommandWait).

#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_topics.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/publisher.h"
#include "services/timing/topic_monitor.h"
#include "supervisor/supervisor.h"

namespace ehs::services {

enum class SupervisorStart { kAutoRun, kOperated };

class SupervisorNode {
 public:
  // Throws config::ConfigError for a bad SupervisorConfig in the scenario.
  SupervisorNode(const config::Scenario& scenario, const LoopSettings& settings,
                 Publisher<msg::ValveCommand>& commands, Publisher<msg::SupervisorStatus>& status,
                 SupervisorStart start = SupervisorStart::kAutoRun,
                 Publisher<msg::ModeAck>* acks = nullptr,
                 double auto_run_join_window_s = config::RigTiming().auto_run_join_window_s());

  void on_request(const msg::ValveRequest& m, std::int64_t now_ns);
  void on_sensor(const msg::SensorSample& m, std::int64_t now_ns);
  void on_command(const msg::ModeCommand& m, std::int64_t now_ns);
  void on_request_liveliness(bool alive, std::int64_t now_ns);
  void on_request_deadline(std::uint64_t total, std::int64_t now_ns);
  // Wall-clock watchdog (lockstep stall) and idle command handling; call every
  // period or so.
  void poll(std::int64_t now_ns);
  // Deactivate: the valve to null with the given reason, answered on the newest sample.
  void enter_safe_state(const std::string& reason, std::int64_t now_ns);
  void publish_status(std::int64_t now_ns);

  // The valve is held at its safe state (HOLD, FAULT, ESTOP, RUNNING past the
  // tolerated misses, or stopped).
  bool safe_state() const;
  // The latched fault (with the service's verdict on the controller), or why
  // the valve is safe while RUNNING; empty otherwise.
  std::string fault_reason() const;
  supervisor::Mode mode() const;
  // Why the current mode was entered (the status's mode_reason).
  std::string mode_reason() const;
  bool received_any() const;
  msg::TimingStats request_stats(std::int64_t now_ns, bool final_report) const;
  msg::TimingStats sensor_stats(std::int64_t now_ns, bool final_report) const;

 private:
  struct QueuedCommand {
    supervisor::ModeCommand command;
    std::string client;
    bool reset_estimates = false;
  };

  // One Supervisor step for sensor sample `sample` (its time is the step's t).
  const supervisor::SupervisorOutput& step(const msg::SensorSample& sample,
                                           const std::optional<msg::ValveRequest>& request,
                                           std::int64_t now_ns);
  void step_and_answer(const msg::SensorSample& sample,
                       const std::optional<msg::ValveRequest>& request,
                       const msg::SampleStamp& answer, bool publish_held, std::int64_t now_ns);
  void step_without_request(std::int64_t now_ns);
  void controller_lost(const std::string& verdict, std::int64_t now_ns);
  void handle_ack(const supervisor::SupervisorOutput& out, std::int64_t now_ns);
  void publish_command(const msg::ValveCommand& c);
  void publish_status_locked(std::int64_t now_ns);
  bool safe_locked() const;
  // Operator commands drive it: operated from the start, or an auto-run
  // supervisor that joined a running loop.
  bool operated_locked() const { return start_ == SupervisorStart::kOperated || joined_late_; }
  std::string fault_reason_locked() const;

  const LoopSettings settings_;
  const SupervisorStart start_;
  Publisher<msg::ValveCommand>& commands_;
  Publisher<msg::SupervisorStatus>& status_;
  Publisher<msg::ModeAck>* acks_;

  mutable std::mutex mu_;
  supervisor::Supervisor sup_;
  const double join_window_s_;   // RigTiming.auto_run_join_window_s
  bool started_ = false;         // the first request's law taken (auto-run: auto_run() called)
  bool joined_late_ = false;     // auto-run, first sample past the join window: STANDBY, operated
  std::optional<double> first_sample_t_;  // plant time of the first sensor sample received
  bool stopped_ = false;         // enter_safe_state(): the service is leaving
  std::string stop_reason_;
  bool liveliness_alive_ = true;
  bool stalled_ = false;         // lockstep: the pending sample waited lockstep_stall_timeout_s
  bool controller_alive_ = true;  // liveliness and not stalled
  std::string controller_verdict_;  // why the service judged the controller lost
  std::optional<msg::SensorSample> newest_sensor_;
  std::int64_t newest_sensor_arrival_ns_ = 0;
  std::optional<std::uint64_t> stepped_seq_;        // newest sample stepped
  std::optional<msg::ValveRequest> waiting_request_;  // lockstep: ahead of its sensor sample
  std::optional<msg::ValveCommand> last_command_;
  std::int64_t last_step_wall_ns_ = 0;
  double last_t_ = 0.0;
  supervisor::CommandSource last_source_ = supervisor::CommandSource::kIdle;
  std::uint32_t consecutive_misses_ = 0;
  std::deque<QueuedCommand> queued_;
  std::optional<QueuedCommand> in_flight_;  // the command of the current step
  msg::ControlLawId request_law_ = msg::LAW_NARC;
  std::uint32_t law_switches_ = 0;
  bool reset_estimates_ = false;
  std::deque<std::string> fault_history_;
  std::uint64_t forwarded_ = 0;
  std::uint64_t limited_ = 0;
  TopicMonitor requests_;
  TopicMonitor sensors_;
};

}  // namespace ehs::services
