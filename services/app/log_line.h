#pragma once
// How a rig program writes to its log: "ehs-plant: <text>" on stderr, flushed.

#include <string>

namespace ehs::services {

void log_line(const char* service, const std::string& text);

}  // namespace ehs::services
