#include "services/timing/arrival_watchdog.h"

#include <stdexcept>
#include <string>

namespace ehs::services {

ArrivalWatchdog::ArrivalWatchdog(std::int64_t period_ns) : period_ns_(period_ns) {
  if (period_ns_ <= 0) {
    throw std::invalid_argument("watchdog period must be positive, got " +
                                std::to_string(period_ns_) + " ns");
  }
}

void ArrivalWatchdog::on_arrival(std::int64_t now_ns) {
  if (seen_ && now_ns - last_ns_ > period_ns_) {
    misses_ += static_cast<std::uint64_t>((now_ns - last_ns_) / period_ns_);
  }
  seen_ = true;
  last_ns_ = now_ns;
}

bool ArrivalWatchdog::overdue(std::int64_t now_ns) const {
  return seen_ && now_ns - last_ns_ > period_ns_;
}

}  // namespace ehs::services
