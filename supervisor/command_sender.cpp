#include "supervisor/command_sender.h"

namespace ehs::supervisor {

std::string describe(const CommandSender& s) {
  if (s.empty()) return "";
  return (s.client.empty() ? std::string("unnamed client") : s.client) + ", " +
         (s.participant.empty() ? std::string("participant unknown") : "participant " + s.participant);
}

}  // namespace ehs::supervisor
