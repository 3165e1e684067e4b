#include "services/topics/command_source.h"

namespace ehs::services {
namespace {

using supervisor::CommandSource;

// The registry's ids are the wire's values (the names: vocabulary_test.cpp).
constexpr bool same(msg::CommandSource wire, CommandSource s) {
  return static_cast<int>(wire) == static_cast<int>(s);
}
static_assert(same(msg::COMMAND_IDLE, CommandSource::kIdle));
static_assert(same(msg::COMMAND_FROM_REQUEST, CommandSource::kRequest));
static_assert(same(msg::COMMAND_HELD_REQUEST, CommandSource::kHeldRequest));
static_assert(same(msg::COMMAND_SAFE_NULL, CommandSource::kSafeNull));
static_assert(same(msg::COMMAND_POSITION_HOLD, CommandSource::kPositionHold));

}  // namespace

msg::CommandSource to_msg(CommandSource source) { return static_cast<msg::CommandSource>(source); }

bool is_safe_source(std::uint32_t wire) {
  const supervisor::CommandSourceEntry* e = supervisor::find_command_source(wire);
  return e != nullptr && e->safe;
}

bool is_request_source(std::uint32_t wire) {
  const supervisor::CommandSourceEntry* e = supervisor::find_command_source(wire);
  return e != nullptr && e->from_request;
}

std::string command_source_name(std::uint32_t wire) {
  const supervisor::CommandSourceEntry* e = supervisor::find_command_source(wire);
  return e ? std::string(e->text) : "unknown source " + std::to_string(wire);
}

}  // namespace ehs::services
