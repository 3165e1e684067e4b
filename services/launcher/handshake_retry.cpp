#include "services/launcher/handshake_retry.h"

#include <sys/wait.h>

#include <iostream>
#include <string>

#include "services/app/exit_codes.h"

namespace ehs::services {

bool handshake_stalled(const ChildProcess& c) {
  return WIFEXITED(c.status()) && WEXITSTATUS(c.status()) == kExitHandshakeStalled;
}

RigRunResult retry_stalled_handshakes(std::uint32_t attempts,
                                      const std::function<RigRunResult()>& start) {
  for (std::uint32_t attempt = 1;; ++attempt) {
    try {
      return start();
    } catch (const HandshakeStalled& e) {
      if (attempt >= attempts) {
        throw RigFailure(std::string(e.what()) + "\n(a DDS-Security handshake never finished in " +
                         std::to_string(attempts) +
                         " start(s); docs/security.md, \"Known limits\")");
      }
      std::cerr << "ehs-rig: secure start-up: " << e.what()
                << "\nehs-rig: starting the services again with fresh participants (start "
                << attempt + 1 << " of " << attempts << "; docs/security.md, \"Known limits\")\n";
    }
  }
}

}  // namespace ehs::services
