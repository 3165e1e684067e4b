#pragma once
// The one place the services read the wall clock: nanoseconds since the Unix
// epoch (system clock), comparable between processes on one host and, as far
// as the clocks are synchronised, between hosts. The loop logic gets it as an
// argument.

#include <chrono>
#include <cstdint>

namespace ehs::services {

inline std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace ehs::services
