#include "services/launcher/launcher_reports.h"

#include "services/topics/topic_names.h"

namespace ehs::services {

LauncherReports::LauncherReports(DdsParticipant& dds) {
  state_reader_ = dds.subscribe<msg::ServiceState>(
      topics::kServiceState, TopicKind::kState, [this](const msg::ServiceState& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        states_[m.service().to_string()] = m;
        if (m.state() == msg::LIFECYCLE_ACTIVE) {
          first_active_.emplace(m.service().to_string(), std::chrono::steady_clock::now());
        }
      });
  stats_reader_ = dds.subscribe<msg::TimingStats>(
      topics::kTimingStats, TopicKind::kState, [this](const msg::TimingStats& m, std::int64_t) {
        if (!m.final_report()) return;
        std::lock_guard<std::mutex> lock(mu_);
        finals_[m.service().to_string() + " " + m.topic().to_string()] = m;
      });
  supervisor_reader_ = dds.subscribe<msg::SupervisorStatus>(
      topics::kSupervisorStatus, TopicKind::kState,
      [this](const msg::SupervisorStatus& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        supervisor_ = m;
      });
}

bool LauncherReports::active(const std::string& service) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = states_.find(service);
  return it != states_.end() && it->second.state() == msg::LIFECYCLE_ACTIVE;
}

std::optional<std::chrono::steady_clock::time_point> LauncherReports::first_active(
    const std::string& service) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = first_active_.find(service);
  if (it == first_active_.end()) return std::nullopt;
  return it->second;
}

std::string LauncherReports::detail(const std::string& service) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = states_.find(service);
  return it == states_.end() ? std::string() : it->second.detail().to_string();
}

std::string LauncherReports::failures() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string text;
  for (const auto& [name, st] : states_) {
    if (st.state() == msg::LIFECYCLE_FAILED) text += "; " + name + " reported: " + st.detail().to_string();
  }
  return text;
}

std::vector<msg::TimingStats> LauncherReports::finals() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<msg::TimingStats> out;
  for (const auto& [key, st] : finals_) out.push_back(st);
  return out;
}

bool LauncherReports::fault_latched() const {
  std::lock_guard<std::mutex> lock(mu_);
  return supervisor_ &&
         (supervisor_->mode() == msg::MODE_FAULT || supervisor_->mode() == msg::MODE_ESTOP);
}

std::string LauncherReports::supervisor_fault() const {
  std::lock_guard<std::mutex> lock(mu_);
  return supervisor_ ? supervisor_->fault_reason().to_string() : std::string();
}

}  // namespace ehs::services
