#include "supervisor/supervisor_config_check.h"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <set>

#include "config/config_error.h"
#include "config/config_loader.h"
#include "supervisor/mode_machine.h"

namespace ehs::supervisor {
namespace {

std::string num(double v) { return config::config_value_text(v); }

}  // namespace

void check_supervisor_config(const config::SupervisorConfig& c, const std::string& origin) {
  config::validate(c, origin);

  const auto& s = c.stroke();
  if (s.min_position_m() >= s.max_position_m()) {
    throw config::ConfigError(origin, 0, "stroke.min_position_m",
                              "value " + num(s.min_position_m()) +
                                  " must be below stroke.max_position_m = " +
                                  num(s.max_position_m()));
  }
  const auto& m = c.miss_policy();
  if (m.escalate_after_misses() <= m.tolerated_misses()) {
    throw config::ConfigError(origin, 0, "miss_policy.escalate_after_misses",
                              "value " + std::to_string(m.escalate_after_misses()) +
                                  " must be greater than miss_policy.tolerated_misses = " +
                                  std::to_string(m.tolerated_misses()));
  }
  const auto& w = c.loop_watchdog();
  for (const auto& [name, periods] :
       {std::pair<const char*, std::uint32_t>{"loop_watchdog.plant_lost_periods",
                                              w.plant_lost_periods()},
        {"loop_watchdog.filter_lost_periods", w.filter_lost_periods()}}) {
    // One period is a single late sample; the watchdog must not fire on jitter.
    if (periods < 2 || periods > 100000) {
      throw config::ConfigError(origin, 0, name,
                                "value " + std::to_string(periods) +
                                    " is outside 2..100000 periods of the sample time");
    }
  }
  std::set<std::string> seen;
  for (int i = 0; i < c.law_size(); ++i) {
    const std::string field = "law[" + std::to_string(i) + "]";
    // Unknown and empty names: config::validate (the (control_law) option).
    if (!seen.insert(c.law(i)).second) {
      throw config::ConfigError(origin, 0, field, "law '" + c.law(i) + "' is listed twice");
    }
  }
  const auto& laws = c.law_size() > 0 ? std::vector<std::string>(c.law().begin(), c.law().end())
                                      : built_in_laws();
  if (std::find(laws.begin(), laws.end(), c.initial_law()) == laws.end()) {
    throw config::ConfigError(origin, 0, "initial_law",
                              "value '" + c.initial_law() + "' is not one of the laws");
  }
}

}  // namespace ehs::supervisor
