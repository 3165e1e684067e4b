#pragma once
// Who sent a mode command, as the supervisor records it in the fault history
// (fault_record.h): the name the client gives itself (ModeCommand.client,
// "ehsctl@4242") and the participant the command came from, as the service
// saw it on the bus (the writer's participant name and GUID prefix and, under
// DDS-Security, the certificate subject it authenticated with). The client
// name is what the sender claims; the participant is what the middleware
// says. Pure data: the node fills it, the supervisor only copies and prints it.

#include <string>

namespace ehs::supervisor {

struct CommandSender {
  std::string client;       // empty: the command named no client
  std::string participant;  // empty: not known (ehs-sim, a scheduled switch, the in-memory bus)

  bool empty() const { return client.empty() && participant.empty(); }
};

// "ehsctl@4242, participant 01.0f.a3.5e.c2.11.00.00.01.00.00.00 (ehsctl)";
// a missing part reads "unnamed client" / "participant unknown"; "" when both are.
std::string describe(const CommandSender& s);

}  // namespace ehs::supervisor
