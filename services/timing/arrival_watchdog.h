#pragma once
// The services' own deadline watchdog on sample arrivals: the reference
// signal, because the DDS deadline timer of Fast DDS 2.9.1 is truncated to
// whole milliseconds (docs/distributed-rig.md). Counts one miss for every
// whole watchdog period that passed without an arrival, the way the DDS
// deadline counts, and tells whether the topic is overdue right now.
// Pure: times are arguments.

#include <cstdint>

namespace ehs::services {

class ArrivalWatchdog {
 public:
  // Throws std::invalid_argument unless period_ns > 0.
  explicit ArrivalWatchdog(std::int64_t period_ns);

  void on_arrival(std::int64_t now_ns);
  // No arrival for longer than the period (false before the first arrival:
  // that is the startup timeout's business).
  bool overdue(std::int64_t now_ns) const;
  bool seen_any() const { return seen_; }
  std::int64_t last_arrival_ns() const { return last_ns_; }
  std::uint64_t misses() const { return misses_; }

 private:
  std::int64_t period_ns_;
  bool seen_ = false;
  std::int64_t last_ns_ = 0;
  std::uint64_t misses_ = 0;
};

}  // namespace ehs::services
