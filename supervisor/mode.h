#pragma once
// The supervisor's modes and the operator's mode commands (docs/supervisor.md).
// The numeric values follow the DDS enums SupervisorMode and ModeCommandKind of
// idl/ehs_topics.idl, so the services convert by value.

#include <cstdint>
#include <optional>
#include <string_view>

namespace ehs::supervisor {

enum class Mode : std::uint8_t {
  kInit = 0,     // no valid plant measurement yet; valve null
  kStandby = 1,  // plant seen, not armed; valve null
  kArmed = 2,    // ready to start; valve null
  kRunning = 3,  // valid controller requests reach the valve, within the limits
  kHold = 4,     // safe state, not latched: start resumes
  kFault = 5,    // safe state, latched: reset, arm and start to resume
  kEstop = 6,    // valve null, latched: reset, arm and start to resume
};
inline constexpr int kModeCount = 7;

enum class CommandKind : std::uint8_t {
  kArm = 0,
  kStart = 1,
  kHold = 2,
  kStop = 3,
  kEstop = 4,
  kReset = 5,
  kSwitchLaw = 6,
};
inline constexpr int kCommandKindCount = 7;

// "INIT", "STANDBY", ... as the status and the docs write them.
std::string_view to_string(Mode mode);
// "arm", "start", ..., "switch", as the CLI writes them.
std::string_view to_string(CommandKind kind);
std::optional<CommandKind> parse_command_kind(std::string_view name);

// FAULT and ESTOP leave only by an explicit reset.
constexpr bool is_latched(Mode mode) { return mode == Mode::kFault || mode == Mode::kEstop; }

}  // namespace ehs::supervisor
