#pragma once
// A scenario's scheduled law switches (Scenario.law_switch) as sample indices:
// the switch at time_s acts at the boundary of sample k = round(time_s / T),
// before that sample's update. ehs-sim, ehs-controller and ehs-supervisor all
// read the schedule through this one function, so they switch at the same k.
// The loader (config/config_loader.cpp) has checked the laws and the order
// (one switch per sample, increasing).

#include <cstdint>
#include <vector>

#include "controller/control_law_factory.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

struct ScheduledSwitch {
  std::uint64_t k = 0;
  LawId law = LawId::kNarc;
  bool keep_estimates = true;
};

// In time order. Throws std::invalid_argument for an unknown law (a scenario
// that did not go through the loader).
std::vector<ScheduledSwitch> law_schedule(const config::Scenario& scenario);

}  // namespace ehs::control
