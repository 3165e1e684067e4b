#pragma once
// What a service tells the rig about itself: its lifecycle state on
// ehs/service_state and its timing statistics on ehs/timing_stats, and its
// health file.
//
// Health: while ACTIVE, each periodic stats report judges its input topic;
// the health file is refreshed when every input reported so far received new
// samples since its previous report without losing the writer's liveliness,
// and removed otherwise and on any other lifecycle state.

#include <memory>
#include <string>
#include <vector>

#include "idl/ehs_topics.h"
#include "services/app/health_file.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

class ServiceReporter {
 public:
  ServiceReporter(DdsParticipant& dds, std::string service, const std::string& health_file);
  // Waits (bounded) for the final reports to be acknowledged, and logs whether they were.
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
  HealthFile health_;
  std::unique_ptr<Publisher<msg::ServiceState>> state_;
  std::unique_ptr<Publisher<msg::TimingStats>> stats_;
  bool active_ = false;
  std::vector<InputHealth> inputs_;
};

}  // namespace ehs::services
