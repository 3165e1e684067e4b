#pragma once
// Where a valve command came from: the supervisor's five command sources, one
// row each (id, name, text). The ids are the values of idl/ehs_topics.idl
// CommandSource, carried in ValveCommand.source; tests/services/vocabulary_test.cpp
// ties the rows to that enum by position and name. Adding a source is one
// enumerator, one row and one IDL enumerator.

#include <cstdint>
#include <string_view>
#include <vector>

namespace ehs::supervisor {

enum class CommandSource : std::uint8_t {
  kIdle = 0,          // INIT, STANDBY, ARMED: 0 mA
  kRequest = 1,       // the controller's request of this step, within the limits
  kHeldRequest = 2,   // the last valid request, held over a tolerated miss
  kSafeNull = 3,      // safe state 0 mA (HOLD, FAULT, ESTOP, RUNNING past the tolerated misses)
  kPositionHold = 4,  // safe state by the fallback position hold
};

struct CommandSourceEntry {
  CommandSource source;
  std::string_view name;  // the IDL enumerator after COMMAND_, in lower case
  std::string_view text;  // what ehsctl and the logs print
  bool safe;              // the valve is held at a safe state
  bool from_request;      // the command is a controller's request (this one or held)
};

// Every source, in id order.
const std::vector<CommandSourceEntry>& command_sources();
const CommandSourceEntry& source_entry(CommandSource source);
// nullptr for a value no source has (a newer or corrupt writer).
const CommandSourceEntry* find_command_source(std::uint32_t id);

// "idle", "request", "held request", "safe state: valve null", ...
inline std::string_view to_string(CommandSource source) { return source_entry(source).text; }
inline bool is_safe(CommandSource source) { return source_entry(source).safe; }
inline bool is_from_request(CommandSource source) { return source_entry(source).from_request; }

}  // namespace ehs::supervisor
