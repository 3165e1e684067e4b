#pragma once
// What ehs-rig hears from its services on the state topics: each service's
// lifecycle state (ehs/service_state) and the final timing reports
// (ehs/timing_stats with final_report set). Thread-safe: DDS threads write,
// the launcher reads.

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "idl/ehs_topics.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

class LauncherReports {
 public:
  explicit LauncherReports(DdsParticipant& dds);

  bool active(const std::string& service) const;
  // When ehs-rig first heard the service report ACTIVE (nullopt: not yet).
  // A short secure run can end before ehs-rig's own reader has matched, and
  // a service can be FINISHED before another is ACTIVE: the time each was
  // first heard active says when all were, whenever it is asked.
  std::optional<std::chrono::steady_clock::time_point> first_active(
      const std::string& service) const;
  // The service's last lifecycle detail ("" when it reported none).
  std::string detail(const std::string& service) const;
  // "; <service> reported: <detail>" for every service that reported FAILED.
  std::string failures() const;
  std::vector<msg::TimingStats> finals() const;
  // The supervisor's newest status said FAULT or ESTOP.
  bool fault_latched() const;
  // Its fault reason ("" without a status).
  std::string supervisor_fault() const;

 private:
  mutable std::mutex mu_;
  std::map<std::string, msg::ServiceState> states_;
  std::map<std::string, std::chrono::steady_clock::time_point> first_active_;
  std::map<std::string, msg::TimingStats> finals_;  // key: service + topic
  std::optional<msg::SupervisorStatus> supervisor_;  // its newest status
  std::unique_ptr<Subscription> state_reader_;
  std::unique_ptr<Subscription> stats_reader_;
  std::unique_ptr<Subscription> supervisor_reader_;
};

}  // namespace ehs::services
