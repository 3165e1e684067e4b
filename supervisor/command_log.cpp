#include "supervisor/command_log.h"

namespace ehs::supervisor {

CommandLog::Entry* CommandLog::find(const std::string& client, std::uint64_t request_id) {
  for (Entry& e : entries_) {
    if (e.request_id == request_id && e.client == client) return &e;
  }
  return nullptr;
}

const CommandLog::Entry* CommandLog::find(const std::string& client,
                                          std::uint64_t request_id) const {
  for (const Entry& e : entries_) {
    if (e.request_id == request_id && e.client == client) return &e;
  }
  return nullptr;
}

CommandLog::Seen CommandLog::arrived(const std::string& client, std::uint64_t request_id) {
  if (request_id == 0 || capacity_ == 0) return Seen::kNew;
  if (const Entry* e = find(client, request_id)) return e->ack ? Seen::kAnswered : Seen::kQueued;
  entries_.push_back(Entry{client, request_id, std::nullopt});
  while (entries_.size() > capacity_) entries_.pop_front();
  return Seen::kNew;
}

void CommandLog::answered(const std::string& client, std::uint64_t request_id,
                          const LoggedAck& ack) {
  if (Entry* e = find(client, request_id)) e->ack = ack;
}

std::optional<LoggedAck> CommandLog::answer(const std::string& client,
                                            std::uint64_t request_id) const {
  const Entry* e = find(client, request_id);
  if (e == nullptr) return std::nullopt;
  return e->ack;
}

}  // namespace ehs::supervisor
