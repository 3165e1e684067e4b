#include "dashboard_cli/dashboard_client.h"

#include <unistd.h>

#include <random>
#include <utility>
#include <thread>

#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::dashboard {
namespace {

namespace topics = services::topics;
using services::TopicKind;

constexpr std::chrono::milliseconds kWaitStep{5};
// The supervisor publishes its status every 100 ms (ehs_supervisor_main.cpp):
// a status published after this client started arrives within one period on
// a quiet host. Ten periods cover a loaded one; after that (a stopped
// supervisor, or a host clock far ahead of ours) the newest durable status
// is shown.
constexpr std::chrono::milliseconds kLiveStatusMax{1000};
// A command whose ack has not come after this long is sent again, with the
// same request id (the supervisor executes it once and answers a repeat with
// the same ack: supervisor/command_log.h). The supervisor answers within a
// step or kIdleCommandWaitNs (20 ms) on a quiet host; twenty clients at once
// on two loaded cores took up to a few hundred ms (docs/ehsctl.md).
constexpr std::chrono::milliseconds kResendAfter{500};

}  // namespace

DashboardClient::DashboardClient(const config::RigConfig& rig, const std::string& qos_file,
                                 bool loop_topics, std::string client)
    : client_(std::move(client)),
      created_ns_(services::wall_clock_ns()),
      dds_(std::make_unique<services::DdsParticipant>(rig, qos_file, "ehsctl")) {
  status_ = dds_->subscribe<msg::SupervisorStatus>(
      topics::kSupervisorStatus, TopicKind::kState,
      [this](const msg::SupervisorStatus& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        // The durable history arrives oldest first; keep the newest.
        if (m.publish_time_ns() >= created_ns_) live_status_ = true;
        if (!snap_.status || m.publish_time_ns() >= snap_.status->publish_time_ns()) snap_.status = m;
      });
  acks_ = dds_->subscribe<msg::ModeAck>(
      topics::kModeAck, TopicKind::kState, [this](const msg::ModeAck& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        if (awaited_id_ != 0 && m.request_id() == awaited_id_ && m.client().to_string() == client_) ack_ = m;
      });
  stats_ = dds_->subscribe<msg::TimingStats>(
      topics::kTimingStats, TopicKind::kState, [this](const msg::TimingStats& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        snap_.stats[{m.service().to_string(), m.topic().to_string()}] = m;
      });
  if (!loop_topics) return;
  sensor_ = dds_->subscribe<msg::SensorSample>(
      topics::kSensorSample, TopicKind::kLoop, [this](const msg::SensorSample& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        snap_.sensor = m;
      });
  request_ = dds_->subscribe<msg::ValveRequest>(
      topics::kValveRequest, TopicKind::kLoopRequest,
      [this](const msg::ValveRequest& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        snap_.request = m;
      });
  valve_ = dds_->subscribe<msg::ValveCommand>(
      topics::kValveCommand, TopicKind::kLoop, [this](const msg::ValveCommand& m, std::int64_t) {
        std::lock_guard<std::mutex> lock(mu_);
        snap_.command = m;
      });
}

DashboardClient::~DashboardClient() {
  // Readers first: their callbacks use this object.
  valve_.reset();
  request_.reset();
  sensor_.reset();
  stats_.reset();
  acks_.reset();
  status_.reset();
  commands_.reset();
}

bool DashboardClient::wait_for_supervisor(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (snap_.status) break;
    }
    if (std::chrono::steady_clock::now() >= deadline || supervisor_handshake_stalled()) {
      missing_ = Missing::kStatus;
      return false;
    }
    std::this_thread::sleep_for(kWaitStep);
  }
  // A late joiner first receives the durable history (up to 16 statuses, the
  // newest of which can be older than the last command a previous ehsctl
  // sent): wait for a status published after this client started, so what
  // is shown is the supervisor's current state. (Draining the history "until
  // quiet" showed a stale status on a loaded machine.)
  const auto live_deadline = std::chrono::steady_clock::now() + kLiveStatusMax;
  while (std::chrono::steady_clock::now() < live_deadline) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (live_status_) break;
    }
    std::this_thread::sleep_for(kWaitStep);
  }
  return true;
}

bool DashboardClient::supervisor_handshake_stalled() const {
  for (const std::string& name : dds_->stalled_handshakes(services::wall_clock_ns())) {
    if (name == topics::kServiceSupervisor) return true;
  }
  return false;
}

Snapshot DashboardClient::snapshot() const {
  std::lock_guard<std::mutex> lock(mu_);
  return snap_;
}

std::optional<msg::ModeAck> DashboardClient::command(msg::ModeCommandKind kind,
                                                     msg::ControlLawId law, bool reset_estimates,
                                                     std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  // Only when a command is sent: under DDS-Security a read-only identity
  // (observer) may not create this writer at all.
  if (!commands_) {
    commands_ = dds_->publisher<msg::ModeCommand>(topics::kModeCommand, TopicKind::kCommand);
  }
  if (!wait_for_supervisor(timeout)) return std::nullopt;
  // The command topic is volatile: only a matched reader gets it. The ack
  // reader is matched too, so the ack is sent to this client, not only kept
  // in the supervisor's durable history (whose depth a burst of other
  // clients' acks can exceed).
  while (commands_->matched_readers() == 0 || acks_->matched_writers() == 0) {
    if (std::chrono::steady_clock::now() >= deadline || supervisor_handshake_stalled()) {
      missing_ = Missing::kCommandPath;
      return std::nullopt;
    }
    std::this_thread::sleep_for(kWaitStep);
  }
  std::random_device rd;
  const std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32U) | rd() | 1U;
  {
    std::lock_guard<std::mutex> lock(mu_);
    awaited_id_ = id;
    ack_.reset();
  }
  msg::ModeCommand m;
  m.request_id(id);
  m.client(client_);
  m.command(kind);
  m.law(law);
  m.reset_estimates(reset_estimates);
  m.publish_time_ns(services::wall_clock_ns());
  commands_->publish(m);
  sends_ = 1;
  missing_ = Missing::kAck;
  auto resend = std::chrono::steady_clock::now() + kResendAfter;
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (ack_) {
        missing_ = Missing::kNothing;
        return ack_;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return std::nullopt;
    if (now >= resend) {
      commands_->publish(m);  // the same request id: executed once (supervisor/command_log.h)
      ++sends_;
      resend = now + kResendAfter;
    }
    std::this_thread::sleep_for(kWaitStep);
  }
}

}  // namespace ehs::dashboard
