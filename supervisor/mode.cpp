#include "supervisor/mode.h"

#include <array>

namespace ehs::supervisor {
namespace {

constexpr std::array<std::string_view, kModeCount> kModeNames = {
    "INIT", "STANDBY", "ARMED", "RUNNING", "HOLD", "FAULT", "ESTOP"};
constexpr std::array<std::string_view, kCommandKindCount> kCommandNames = {
    "arm", "start", "hold", "stop", "estop", "reset", "switch"};

}  // namespace

std::string_view to_string(Mode mode) { return kModeNames.at(static_cast<std::size_t>(mode)); }

std::string_view to_string(CommandKind kind) {
  return kCommandNames.at(static_cast<std::size_t>(kind));
}

std::optional<CommandKind> parse_command_kind(std::string_view name) {
  for (std::size_t i = 0; i < kCommandNames.size(); ++i) {
    if (kCommandNames[i] == name) return static_cast<CommandKind>(i);
  }
  return std::nullopt;
}

}  // namespace ehs::supervisor
