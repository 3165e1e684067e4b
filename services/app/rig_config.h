#pragma once
// Loading the rig configuration (idl/ehs_rig.proto) with every check done
// once, before a process joins the DDS domain: the text-format syntax and the
// (min)/(max) ranges of doubles (config::load_file), then the integer ranges
// and the rules that span fields. Errors are config::ConfigError naming file,
// line, field and value.

#include <cstdint>
#include <string>

#include "config/config_error.h"
#include "idl/ehs_config.pb.h"
#include "idl/ehs_rig.pb.h"

namespace ehs::services {

// Reads, resolves (config::resolve_config_path) and validates a rig file.
config::RigConfig load_rig_config(const std::string& path);

// Validates an already parsed rig config (origin names it in errors), and its
// consistency with the scenario's sample time.
void validate_rig_config(const config::RigConfig& rig, const std::string& origin);
void check_rig_against_scenario(const config::RigConfig& rig, const config::Scenario& scenario,
                                const std::string& origin);

// The shipped default: configs/rig/lockstep.pbtxt.
inline constexpr const char* kDefaultRigFile = "rig/lockstep.pbtxt";

// Seconds to integer nanoseconds (config values are seconds).
std::int64_t to_ns(double seconds);
// "10 s", "0.05 s": a duration for messages.
std::string seconds_text(double seconds);

}  // namespace ehs::services
