#pragma once
// ehsctl's view of the rig over Fast DDS: joins the domain with the rig
// config's transport and discovery (as the services do), keeps the newest
// sample of every topic it shows, and sends mode commands and waits for
// their acknowledgement.

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dashboard_cli/dashboard_view.h"
#include "idl/ehs_rig.pb.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::dashboard {

class DashboardClient {
 public:
  // loop_topics: also subscribe to the 1 kHz loop topics (watch). client:
  // the name its commands carry (ModeCommand.client, for the fault history).
  DashboardClient(const config::RigConfig& rig, const std::string& qos_file, bool loop_topics,
                  std::string client);
  ~DashboardClient();

  // Waits until the supervisor's status arrived (it exists) or the timeout,
  // then until a status published after this client started (see the .cpp).
  bool wait_for_supervisor(std::chrono::milliseconds timeout);
  Snapshot snapshot() const;

  // Sends the command once the supervisor reads commands and this client
  // reads its acks, and again with the same request id while no ack came
  // (the supervisor executes it once: supervisor/command_log.h); nullopt
  // when no supervisor answered within the timeout.
  std::optional<msg::ModeAck> command(msg::ModeCommandKind kind, msg::ControlLawId law,
                                      bool reset_estimates, std::chrono::milliseconds timeout);

  // What the last wait_for_supervisor() or command() that returned no
  // answer was missing, for the error message.
  enum class Missing : std::uint8_t {
    kNothing,      // it answered
    kStatus,       // no status: no supervisor on this domain (or not matched)
    kCommandPath,  // status, but the command reader or the ack writer never matched
    kAck,          // the command was sent (sends() times) and no ack came
  };
  Missing missing() const { return missing_; }
  // Every endpoint's matched count (and, secure, who never authenticated).
  std::string discovery_summary() const { return dds_->discovery_summary(); }
  int sends() const { return sends_; }

  // Under DDS-Security: the supervisor's participant was discovered at least
  // handshake_timeout_s ago and its handshake with this one never finished
  // (services/pubsub/handshake_watch.h). Such a pair never matches, so the
  // waits above give up at once; a fresh participant may authenticate
  // (docs/security.md, "Known limits"). Always false without security.
  bool supervisor_handshake_stalled() const;

 private:
  mutable std::mutex mu_;
  // A status published after created_ns_ arrived (guarded by mu_).
  bool live_status_ = false;
  Snapshot snap_;
  std::optional<msg::ModeAck> ack_;
  std::uint64_t awaited_id_ = 0;
  Missing missing_ = Missing::kNothing;
  int sends_ = 0;
  std::string client_;
  std::int64_t created_ns_;  // wall clock, ns (services/timing/wall_clock.h)
  std::unique_ptr<services::DdsParticipant> dds_;
  std::unique_ptr<services::Publisher<msg::ModeCommand>> commands_;
  std::unique_ptr<services::Subscription> status_;
  std::unique_ptr<services::Subscription> acks_;
  std::unique_ptr<services::Subscription> stats_;
  std::unique_ptr<services::Subscription> sensor_;
  std::unique_ptr<services::Subscription> request_;
  std::unique_ptr<services::Subscription> valve_;
};

}  // namespace ehs::dashboard
