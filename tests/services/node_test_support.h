#pragma once
// What the in-memory loop tests of services/nodes share.

#include "config/config_loader.h"
#include "idl/ehs_config.pb.h"

namespace ehs::services::testing_support {

// Condition 1 with the stable gains, cut to `duration_s`.
inline config::Scenario stable_condition1(double duration_s) {
  config::Scenario s = config::load_scenario("condition1_nominal.pbtxt");
  config::apply_gains_preset(config::gains_preset_file("stable"), &s);
  s.set_duration_s(duration_s);
  return s;
}

}  // namespace ehs::services::testing_support
