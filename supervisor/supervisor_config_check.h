#pragma once
// Checks on a SupervisorConfig: the (min)/(max) ranges of its doubles and the
// rules that span fields (min_position_m < max_position_m, tolerated_misses <
// escalate_after_misses, initial_law among the laws, no empty or repeated law
// name). Throws config::ConfigError naming origin, field and value.

#include <string>

#include "idl/ehs_supervisor.pb.h"

namespace ehs::supervisor {

void check_supervisor_config(const config::SupervisorConfig& config, const std::string& origin);

}  // namespace ehs::supervisor
