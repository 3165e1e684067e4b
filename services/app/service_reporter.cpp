#include "services/app/service_reporter.h"

#include <unistd.h>

#include "services/app/log_line.h"
#include "services/app/rig_config.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

// How long a stopping service waits for its final reports to be acknowledged
// (returns as soon as every matched reader has them; a dead reader costs it).
constexpr double kFinalReportAckWaitS = 1.0;
constexpr std::size_t kDetailChars = 255;

}  // namespace

ServiceReporter::ServiceReporter(DdsParticipant& dds, std::string service,
                                 const std::string& health_file)
    : dds_(dds),
      service_(std::move(service)),
      health_(health_file),
      state_(dds.publisher<msg::ServiceState>(topics::kServiceState, TopicKind::kState)),
      stats_(dds.publisher<msg::TimingStats>(topics::kTimingStats, TopicKind::kState)) {
  health_.clear();  // a file left by an earlier run of this container says nothing
}

ServiceReporter::~ServiceReporter() {
  health_.clear();
  // The final timing report and lifecycle state are what ehs-rig and the
  // recorder print and keep: give every reader the time to acknowledge them
  // before the writers go (one 100 ms heartbeat of the state profile,
  // configs/qos/ehs_qos.xml, when nothing is lost).
  const int stats_readers = stats_->matched_readers();
  const int state_readers = state_->matched_readers();
  const bool stats_acked = stats_->wait_acknowledged(kFinalReportAckWaitS);
  const bool state_acked = state_->wait_acknowledged(kFinalReportAckWaitS);
  auto outcome = [](bool acked) { return acked ? "acknowledged" : "NOT acknowledged within the wait"; };
  log_line(service_.c_str(), "final reports: timing stats " + std::string(outcome(stats_acked)) +
                                 " by " + std::to_string(stats_readers) +
                                 " matched reader(s), lifecycle state " + outcome(state_acked) + " by " +
                                 std::to_string(state_readers) + " (wait " +
                                 seconds_text(kFinalReportAckWaitS) + ")");
}

void ServiceReporter::judge_health(const msg::TimingStats& s) {
  if (!active_ || s.final_report()) {
    health_.clear();
    return;
  }
  InputHealth* in = nullptr;
  for (auto& i : inputs_) {
    if (i.topic == s.topic().to_string()) in = &i;
  }
  if (in == nullptr) {
    inputs_.push_back(InputHealth{s.topic().to_string(), 0, 0, false});
    in = &inputs_.back();
  }
  in->ok = s.received() > in->received && s.liveliness_lost() == in->liveliness_lost;
  in->received = s.received();
  in->liveliness_lost = s.liveliness_lost();
  bool all_ok = true;
  for (const auto& i : inputs_) all_ok = all_ok && i.ok;
  if (all_ok) {
    health_.touch(service_);
  } else {
    health_.clear();
  }
}

void ServiceReporter::state(msg::LifecycleState s, const std::string& detail) {
  active_ = s == msg::LIFECYCLE_ACTIVE;
  if (!active_) health_.clear();
  msg::ServiceState m;
  m.service(service_);
  m.pid(static_cast<long long>(getpid()));
  m.state(s);
  m.detail(detail.substr(0, kDetailChars));
  m.publish_time_ns(wall_clock_ns());
  state_->publish(m);
}

void ServiceReporter::stats(const msg::TimingStats& s) {
  stats_->publish(s);
  judge_health(s);
}

}  // namespace ehs::services
