#pragma once
// Command-line checks the tools share (CLI11 validators). CLI::Range and
// CLI::PositiveNumber let NaN through (every comparison with it is false)
// and accept 1e300, which overflows the durations made from it.

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace ehs::services {

// The longest wall time a command-line duration or timeout may ask for: a
// week (deadlines are steady_clock time points; 1e300 s would overflow them).
inline constexpr double kMaxWallTimeS = 7 * 24 * 3600.0;

// A finite number in [lo, hi]; the error names the range.
inline CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v < lo || v > hi) {
          return "value " + text + " is not a finite number in [" + CLI::detail::to_string(lo) +
                 ", " + CLI::detail::to_string(hi) + "]";
        }
        return std::string();
      },
      "FINITE in [" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

// A command line's --domain: a DDS domain id is never negative (the upper
// bound is the rig config's domain_id range, checked after the override by
// validate_rig_config, which names --domain).
inline CLI::Validator domain_id_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        long long v = 0;
        if (!CLI::detail::lexical_cast(text, v) || v < 0) {
          return "DDS domain id " + text + " is not a non-negative integer";
        }
        return std::string();
      },
      "DOMAIN");
}

}  // namespace ehs::services
