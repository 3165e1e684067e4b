#pragma once
// The mode commands the supervisor has seen lately, by (client, request_id):
// what makes a re-sent command idempotent. ehsctl re-sends a command whose
// ack did not come with the same request id (docs/ehsctl.md, "Concurrent
// commands"); the supervisor queues a command once, and answers a repeat of
// one it already answered with the same ack again, never by executing it
// twice. Pure; bounded (the oldest entry is forgotten first).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "supervisor/mode.h"

namespace ehs::supervisor {

struct LoggedAck {
  bool accepted = false;
  std::string reason;
  Mode mode_after = Mode::kInit;
};

class CommandLog {
 public:
  enum class Seen : std::uint8_t { kNew, kQueued, kAnswered };

  explicit CommandLog(std::size_t capacity) : capacity_(capacity) {}

  // Looks the command up; a new one is remembered as queued. request_id 0
  // (the supervisor's own switches) is never remembered: always kNew.
  Seen arrived(const std::string& client, std::uint64_t request_id);
  // The command was answered; a repeat gets `ack` (answer()).
  void answered(const std::string& client, std::uint64_t request_id, const LoggedAck& ack);
  // The answer of an answered command; nullopt otherwise.
  std::optional<LoggedAck> answer(const std::string& client, std::uint64_t request_id) const;

 private:
  struct Entry {
    std::string client;
    std::uint64_t request_id = 0;
    std::optional<LoggedAck> ack;
  };
  Entry* find(const std::string& client, std::uint64_t request_id);
  const Entry* find(const std::string& client, std::uint64_t request_id) const;

  std::size_t capacity_;
  std::deque<Entry> entries_;
};

}  // namespace ehs::supervisor
