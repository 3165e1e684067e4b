#include "supervisor/command_source.h"

namespace ehs::supervisor {

const std::vector<CommandSourceEntry>& command_sources() {
  static const std::vector<CommandSourceEntry> rows = {
      {CommandSource::kIdle, "idle", "idle", false, false},
      {CommandSource::kRequest, "from_request", "request", false, true},
      {CommandSource::kHeldRequest, "held_request", "held request", false, true},
      {CommandSource::kSafeNull, "safe_null", "safe state: valve null", true, false},
      {CommandSource::kPositionHold, "position_hold", "safe state: position hold", true, false},
  };
  return rows;
}

const CommandSourceEntry& source_entry(CommandSource source) {
  return command_sources().at(static_cast<std::size_t>(source));
}

const CommandSourceEntry* find_command_source(std::uint32_t id) {
  const auto& rows = command_sources();
  return id < rows.size() ? &rows[id] : nullptr;
}

}  // namespace ehs::supervisor
