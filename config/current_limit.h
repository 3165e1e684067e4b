#pragma once
// The two current limits of a scenario. The hard one is the supervisor's
// (SupervisorConfig.current_limit_ma): what reaches the valve never exceeds
// it. The control law saturates its own output to ControllerConfig.current_limit_ma
// when that is set, else it follows the supervisor's. The law's may be lower,
// never higher: config_loader.cpp refuses such a file, naming it.

#include "idl/ehs_config.pb.h"

namespace ehs::config {

inline double hard_current_limit_ma(const Scenario& s) { return s.supervisor().current_limit_ma(); }

inline double law_current_limit_ma(const Scenario& s) {
  return s.controller().has_current_limit_ma() ? s.controller().current_limit_ma()
                                               : hard_current_limit_ma(s);
}

}  // namespace ehs::config
