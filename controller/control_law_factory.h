#pragma once
// Control laws by name, as configuration and the CLI name them: "pid", "drc", "narc".

#include <memory>
#include <string_view>
#include <vector>

#include "controller/control_law.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

// Throws std::invalid_argument naming the unknown law and the known ones.
std::unique_ptr<ControlLaw> make_control_law(std::string_view name,
                                             const config::ControllerConfig& config,
                                             double sample_time_s);

const std::vector<std::string_view>& control_law_names();

// Throws std::invalid_argument naming `name` and the known laws unless it is one.
void require_known_law(std::string_view name);

}  // namespace ehs::control
