#pragma once
// The one mapping between the supervisor's command sources
// (supervisor/supervisor_io.h CommandSource) and the wire's
// (idl/ehs_topics.idl CommandSource, carried as an integer in
// ValveCommand.source): the same five, by value (checked in command_source.cpp).

#include <cstdint>
#include <optional>
#include <string>

#include "idl/ehs_topics.h"
#include "supervisor/supervisor_io.h"

namespace ehs::services {

msg::CommandSource to_msg(supervisor::CommandSource source);
// Empty for a value no source has (a newer or corrupt writer).
std::optional<supervisor::CommandSource> command_source(std::uint32_t wire);

// The valve is held at a safe state: null or the fallback position hold.
bool is_safe_source(std::uint32_t wire);
// The command is a controller's request (this sample's, or the last one held).
bool is_request_source(std::uint32_t wire);
// "request", "held request", "safe state: valve null", ...; "unknown source 7".
std::string command_source_name(std::uint32_t wire);

}  // namespace ehs::services
