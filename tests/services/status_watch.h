#pragma once
// Every ehs/supervisor_status of a running rig, as a participant of the test
// receives it: the newest one, and the wall time of the first FAULT.

#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <google/protobuf/text_format.h>

#include "config/config_loader.h"
#include "services/pubsub/dds_participant.h"
#include "services/topics/topic_names.h"

namespace ehs::services::testing_support {

class StatusWatch {
 public:
  StatusWatch(const std::string& rig_text, int domain_id, const std::string& name) {
    config::RigConfig rig;
    google::protobuf::TextFormat::ParseFromString(rig_text, &rig);
    rig.set_domain_id(static_cast<std::uint32_t>(domain_id));
    dds_ = std::make_unique<DdsParticipant>(rig, config::resolve_config_path("qos/ehs_qos.xml"),
                                            name);
    sub_ = dds_->subscribe<msg::SupervisorStatus>(
        topics::kSupervisorStatus, TopicKind::kState,
        [this](const msg::SupervisorStatus& s, std::int64_t now) {
          std::lock_guard<std::mutex> lock(mu_);
          last_ = s;
          if (s.mode() == msg::MODE_FAULT && !fault_ns_) {
            fault_ns_ = now;
            fault_reason_ = s.fault_reason().to_string();
          }
        });
  }

  std::optional<msg::SupervisorStatus> last() const {
    std::lock_guard<std::mutex> lock(mu_);
    return last_;
  }
  // The wall time (wall_clock_ns) the first FAULT status arrived, and its reason.
  std::optional<std::int64_t> fault_ns() const {
    std::lock_guard<std::mutex> lock(mu_);
    return fault_ns_;
  }
  std::string fault_reason() const {
    std::lock_guard<std::mutex> lock(mu_);
    return fault_reason_;
  }

  // Polls until the newest status satisfies pred (true) or timeout_s passed.
  template <class Pred>
  bool wait(double timeout_s, Pred pred) const {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    do {
      const auto s = last();
      if (s && pred(*s)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    } while (std::chrono::steady_clock::now() < deadline);
    return false;
  }

  // The newest status in one line, for a failure message.
  std::string describe() const {
    const auto s = last();
    return s ? describe_status(*s) : "no status";
  }

  static std::string describe_status(const msg::SupervisorStatus& s) {
    char line[640];
    std::snprintf(line, sizeof line,
                  "mode %d, sample %llu at t=%.3f, safe %d, fault '%s', mode '%s'",
                  static_cast<int>(s.mode()), static_cast<unsigned long long>(s.last_sample_seq()),
                  s.last_sample_time_s(), s.safe_state() ? 1 : 0,
                  s.fault_reason().to_string().c_str(), s.mode_reason().to_string().c_str());
    return line;
  }

 private:
  std::unique_ptr<DdsParticipant> dds_;
  std::unique_ptr<Subscription> sub_;
  mutable std::mutex mu_;
  std::optional<msg::SupervisorStatus> last_;
  std::optional<std::int64_t> fault_ns_;
  std::string fault_reason_;
};

}  // namespace ehs::services::testing_support
