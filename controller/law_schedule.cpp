#include "controller/law_schedule.h"

#include <cmath>

namespace ehs::control {

std::vector<ScheduledSwitch> law_schedule(const config::Scenario& scenario) {
  std::vector<ScheduledSwitch> schedule;
  for (const config::LawSwitch& sw : scenario.law_switch()) {
    schedule.push_back({static_cast<std::uint64_t>(std::llround(sw.time_s() / scenario.sample_time_s())),
                        parse_law(sw.law()), sw.keep_estimates()});
  }
  return schedule;
}

}  // namespace ehs::control
