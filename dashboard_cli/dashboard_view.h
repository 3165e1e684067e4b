#pragma once
// What ehsctl prints: text for people and JSON for scripts, from the newest
// samples of the rig's topics. Pure formatting: no DDS, no clock, no terminal
// (the caller says whether ANSI is wanted).

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_topics.h"

namespace ehs::dashboard {

// The newest of each topic, as the client saw them.
struct Snapshot {
  std::optional<msg::SupervisorStatus> status;
  std::optional<msg::SensorSample> sensor;
  std::optional<msg::ValveRequest> request;
  std::optional<msg::ValveCommand> command;
  // Keyed by (service, topic).
  std::map<std::pair<std::string, std::string>, msg::TimingStats> stats;
};

// Tracking error (m) over the last refreshes, oldest first.
class ErrorTrend {
 public:
  explicit ErrorTrend(std::size_t length) : length_(length) {}
  void add(double error_m);
  // One character per value, the height of |error| against the largest in view.
  std::string sparkline() const;
  double max_abs() const;

 private:
  std::size_t length_;
  std::deque<double> values_;
};

std::string mode_name(msg::SupervisorMode m);
std::string law_text(msg::ControlLawId id);
std::string command_name(msg::ModeCommandKind k);

// `ehsctl status`
std::string status_text(const msg::SupervisorStatus& s);
std::string status_json(const msg::SupervisorStatus& s);
// `ehsctl watch`: one screen. ansi: clear the screen and highlight the mode.
// The tracking line (xd, x1, error, u_req) comes from one message, the newest
// valve request: x1 is the position the controller answered (xd + z1) and the
// error is xd - x1 of that same sample, whose index the line names; the plant
// and valve lines name their own samples. The estimates are shown as ratios
// to the nominal values of `controller.nominal_model` with the projection
// bounds (1 -+ parameter_bound_fraction) of the law that sent them.
std::string watch_text(const Snapshot& snap, const ErrorTrend& trend, bool ansi,
                       const config::ControllerConfig& controller = {});
std::string watch_json(const Snapshot& snap, const config::ControllerConfig& controller = {});
// `ehsctl faults`
std::string faults_text(const msg::SupervisorStatus& s);
std::string faults_json(const msg::SupervisorStatus& s);
// `ehsctl misses`
std::string misses_text(const Snapshot& snap);
std::string misses_json(const Snapshot& snap);
// The answer to a mode command.
std::string ack_text(const std::string& command, const msg::ModeAck& a);
std::string ack_json(const std::string& command, const msg::ModeAck& a);

// JSON string literal with the escapes JSON requires.
std::string json_string(const std::string& s);

}  // namespace ehs::dashboard
