#pragma once
// Loop logic of ehs-supervisor for the distributed rig: the last writer
// before the valve. msg::ValveRequest (and msg::SensorSample, to know which
// sample is pending) in, msg::ValveCommand and msg::SupervisorStatus out.
// No DDS; time is an argument.
//
// This scope: current saturation and the safe state (valve to null,
// latched) when requests are lost. The full mode machine and limiters are
// supervisor/ (issue 4). Safe state is entered when
//   - the request writer loses its DDS liveliness (controller dead or stopped),
//   - real time: more than max_missed_requests consecutive sensor samples
//     arrive without a usable request (staleness: the reference signal),
//   - lockstep: a sensor sample waits lockstep_stall_timeout_s for its request.
// In the safe state every sensor sample is answered with a null command, so
// a lockstep rig keeps stepping with the valve closed. Before the first
// request nothing is answered: the plant waits (start-up, late joiners).

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_topics.h"
#include "services/nodes/loop_settings.h"
#include "services/pubsub/publisher.h"
#include "services/timing/topic_monitor.h"

namespace ehs::services {

class SupervisorNode {
 public:
  SupervisorNode(const config::Scenario& scenario, const LoopSettings& settings,
                 Publisher<msg::ValveCommand>& commands, Publisher<msg::SupervisorStatus>& status);

  void on_request(const msg::ValveRequest& m, std::int64_t now_ns);
  void on_sensor(const msg::SensorSample& m, std::int64_t now_ns);
  void on_request_liveliness(bool alive, std::int64_t now_ns);
  void on_request_deadline(std::uint64_t total, std::int64_t now_ns);
  // Wall-clock watchdog (lockstep stall); call every period or so.
  void poll(std::int64_t now_ns);
  // Deactivate: safe state with the given reason, answered on the newest sample.
  void enter_safe_state(const std::string& reason, std::int64_t now_ns);
  void publish_status(std::int64_t now_ns);

  bool safe_state() const;
  std::string fault_reason() const;
  bool received_any() const;
  msg::TimingStats request_stats(std::int64_t now_ns, bool final_report) const;
  msg::TimingStats sensor_stats(std::int64_t now_ns, bool final_report) const;

 private:
  enum class State { kWaiting, kForwarding, kSafe };

  void go_safe(const std::string& reason, std::int64_t now_ns);
  void answer_safe(std::int64_t now_ns);
  void publish_command(const msg::ValveCommand& c);
  void publish_status_locked(std::int64_t now_ns);

  const LoopSettings settings_;
  const double limit_ma_;
  Publisher<msg::ValveCommand>& commands_;
  Publisher<msg::SupervisorStatus>& status_;

  mutable std::mutex mu_;
  State state_ = State::kWaiting;
  std::string reason_;
  std::optional<msg::SensorSample> newest_sensor_;
  std::int64_t newest_sensor_arrival_ns_ = 0;
  std::optional<std::uint64_t> last_request_seq_;
  std::uint32_t samples_without_request_ = 0;  // new sensor samples since the last usable request
  std::optional<msg::ValveCommand> last_command_;
  msg::ControlLawId law_ = msg::LAW_NARC;
  std::uint64_t forwarded_ = 0;
  std::uint64_t limited_ = 0;
  std::uint64_t safe_commands_ = 0;
  TopicMonitor requests_;
  TopicMonitor sensors_;
};

}  // namespace ehs::services
