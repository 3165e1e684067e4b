#pragma once
// Cumulative counts the supervisor publishes (since construction).

#include <array>
#include <cstdint>

#include "supervisor/request_validator.h"

namespace ehs::supervisor {

struct SupervisorCounters {
  std::uint64_t steps = 0;
  std::uint64_t requests_accepted = 0;
  // Rejected requests by reason, indexed by RequestRejection.
  std::array<std::uint64_t, kRequestRejectionCount> requests_rejected{};
  std::uint64_t measurements_non_finite = 0;
  std::uint64_t measurements_out_of_order = 0;
  // Samples each limiter changed the command on.
  std::uint64_t saturated = 0;
  std::uint64_t slew_limited = 0;
  std::uint64_t stroke_limited = 0;
  std::uint64_t pressure_limited = 0;
  // RUNNING samples without a fresh valid request, and how they were answered.
  std::uint64_t missed_requests = 0;
  std::uint64_t held_commands = 0;
  // Samples answered with the safe state (HOLD, FAULT, or RUNNING past the tolerated misses).
  std::uint64_t safe_commands = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t faults_latched = 0;  // FAULT and ESTOP entries

  std::uint64_t rejected(RequestRejection r) const {
    return requests_rejected[static_cast<std::size_t>(r)];
  }
  std::uint64_t rejected_total() const {
    std::uint64_t n = 0;
    for (std::uint64_t c : requests_rejected) n += c;
    return n;
  }
};

}  // namespace ehs::supervisor
