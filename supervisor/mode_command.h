#pragma once
// An operator's mode command and the supervisor's answer to it. Every command
// is answered exactly once, in the step that handles it.

#include <cstdint>
#include <string>

#include "supervisor/command_sender.h"
#include "supervisor/mode.h"

namespace ehs::supervisor {

struct ModeCommand {
  std::uint64_t request_id = 0;  // chosen by the client, echoed in the ack
  CommandKind kind = CommandKind::kStop;
  std::string law;               // for kSwitchLaw: "pid", "drc", "narc"
  CommandSender sender;          // into the fault record of a latch it causes
  // A scenario's scheduled switch (Scenario.law_switch), not an operator's:
  // the controller makes it at its sample whatever the mode, so the
  // supervisor records it in every mode too (Guard::kScheduledSwitch).
  bool scheduled = false;
};

struct CommandAck {
  std::uint64_t request_id = 0;
  CommandKind kind = CommandKind::kStop;
  bool accepted = false;
  // Rejected: why, and what to do about it ("cannot start: fault latched
  // (controller lost at t=12.345 s); reset first"). Accepted: what happened.
  std::string reason;
  Mode mode_after = Mode::kInit;
  double t = 0.0;                // supervisor time of the step that handled it, s
};

}  // namespace ehs::supervisor
