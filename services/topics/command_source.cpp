#include "services/topics/command_source.h"

namespace ehs::services {
namespace {

using supervisor::CommandSource;

constexpr bool same(msg::CommandSource wire, CommandSource s) {
  return static_cast<int>(wire) == static_cast<int>(s);
}
static_assert(same(msg::COMMAND_IDLE, CommandSource::kIdle));
static_assert(same(msg::COMMAND_FROM_REQUEST, CommandSource::kRequest));
static_assert(same(msg::COMMAND_HELD_REQUEST, CommandSource::kHeldRequest));
static_assert(same(msg::COMMAND_SAFE_NULL, CommandSource::kSafeNull));
static_assert(same(msg::COMMAND_POSITION_HOLD, CommandSource::kPositionHold));
constexpr std::uint32_t kLastSource = msg::COMMAND_POSITION_HOLD;

}  // namespace

msg::CommandSource to_msg(CommandSource source) { return static_cast<msg::CommandSource>(source); }

std::optional<CommandSource> command_source(std::uint32_t wire) {
  if (wire > kLastSource) return std::nullopt;
  return static_cast<CommandSource>(wire);
}

bool is_safe_source(std::uint32_t wire) {
  return wire == msg::COMMAND_SAFE_NULL || wire == msg::COMMAND_POSITION_HOLD;
}

bool is_request_source(std::uint32_t wire) {
  return wire == msg::COMMAND_FROM_REQUEST || wire == msg::COMMAND_HELD_REQUEST;
}

std::string command_source_name(std::uint32_t wire) {
  const std::optional<CommandSource> s = command_source(wire);
  return s ? std::string(supervisor::to_string(*s)) : "unknown source " + std::to_string(wire);
}

}  // namespace ehs::services
