#pragma once
// The supervisor's command sources (supervisor/command_source.h, the
// registry) on the wire (idl/ehs_topics.idl CommandSource, carried as an
// integer in ValveCommand.source): the same values (checked in
// command_source.cpp), read from a received integer.

#include <cstdint>
#include <string>

#include "idl/ehs_topics.h"
#include "supervisor/command_source.h"

namespace ehs::services {

msg::CommandSource to_msg(supervisor::CommandSource source);

// The valve is held at a safe state: null or the fallback position hold.
bool is_safe_source(std::uint32_t wire);
// The command is a controller's request (this sample's, or the last one held).
bool is_request_source(std::uint32_t wire);
// "request", "held request", "safe state: valve null", ...; "unknown source 7".
std::string command_source_name(std::uint32_t wire);

}  // namespace ehs::services
