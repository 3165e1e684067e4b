#pragma once
// Fast DDS 2.9.1 can leave one DDS-Security handshake unfinished for ever
// (docs/security.md, "Known limits"); the service that sees it exits with
// kExitHandshakeStalled before the run starts (handshake_watch.h). ehs-rig
// then starts the whole rig again: fresh participants, fresh handshakes.

#include <cstdint>
#include <functional>

#include "services/launcher/child_process.h"
#include "services/launcher/rig_runner.h"

namespace ehs::services {

// Thrown by a start of the rig that a stalled handshake ended.
class HandshakeStalled : public RigFailure {
 public:
  using RigFailure::RigFailure;
};

// The process ended with kExitHandshakeStalled.
bool handshake_stalled(const ChildProcess& c);

// start() until it returns, at most `attempts` starts in all; each stalled
// start is said on stderr, and the last one is rethrown as a RigFailure
// naming the number of starts.
RigRunResult retry_stalled_handshakes(std::uint32_t attempts,
                                      const std::function<RigRunResult()>& start);

}  // namespace ehs::services
