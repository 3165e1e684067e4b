#pragma once
// Everything a RigSupervisor (supervisor/rig_supervisor.h) sends, in order:
// the outputs of the scripted rig tests.

#include <cstdint>
#include <vector>

#include "supervisor/rig_supervisor.h"

namespace ehs::supervisor::test {

struct RecordedOutputs : RigOutputs {
  void command(const RigValveCommand& c, std::int64_t) override { commands.push_back(c); }
  void status_changed(std::int64_t) override { ++statuses; }
  void ack(const RigAck& a, std::int64_t) override { acks.push_back(a); }
  std::vector<RigValveCommand> commands;
  int statuses = 0;
  std::vector<RigAck> acks;
};

}  // namespace ehs::supervisor::test
