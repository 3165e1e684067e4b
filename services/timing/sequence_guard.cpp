#include "services/timing/sequence_guard.h"

#include <cmath>

namespace ehs::services {

SequenceGuard::SequenceGuard(SequenceWindow window) : window_(window) {}

bool SequenceGuard::beyond_window(std::uint64_t seq, std::int64_t receive_ns) const {
  if (window_.samples > 0 && seq >= window_.samples) return true;
  if (!any_ || seq <= newest_) return false;
  std::uint64_t allowance = window_.ahead;
  if (window_.wall_period_ns > 0 && receive_ns > newest_receive_ns_) {
    const auto elapsed =
        static_cast<std::uint64_t>((receive_ns - newest_receive_ns_) / window_.wall_period_ns);
    allowance = elapsed > std::numeric_limits<std::uint64_t>::max() - allowance
                    ? std::numeric_limits<std::uint64_t>::max()
                    : allowance + elapsed;
  }
  const std::uint64_t gap = seq - newest_ - 1;  // samples skipped
  return gap > allowance;
}

SequenceVerdict SequenceGuard::check(std::uint64_t seq, double sample_time_s,
                                     std::int64_t receive_ns) {
  if (window_.sample_time_s > 0.0) {
    const double plant_time_s = static_cast<double>(seq) * window_.sample_time_s;
    if (!std::isfinite(sample_time_s) ||
        std::fabs(sample_time_s - plant_time_s) > window_.stamp_tolerance_s) {
      ++stamps_off_;
      return SequenceVerdict::kStampOff;
    }
  }
  if (beyond_window(seq, receive_ns)) {
    const bool coherent = last_jump_ && seq > *last_jump_ &&
                          (window_.samples == 0 || seq < window_.samples) &&
                          seq - *last_jump_ - 1 <= window_.ahead;
    coherent_jumps_ = coherent ? coherent_jumps_ + 1 : 1;
    last_jump_ = seq;
    if (window_.resync_samples == 0 || coherent_jumps_ < window_.resync_samples) {
      ++jumps_;
      return SequenceVerdict::kJump;
    }
    ++resyncs_;  // the writer's sequence is over there: accept it
  }
  last_jump_.reset();
  coherent_jumps_ = 0;
  if (!any_ || seq > newest_) {
    newest_ = seq;
    newest_receive_ns_ = receive_ns;
    any_ = true;
  }
  return SequenceVerdict::kAccepted;
}

void SequenceGuard::restart() {
  if (any_) ++restarts_;
  any_ = false;
  newest_ = 0;
  newest_receive_ns_ = 0;
  last_jump_.reset();
  coherent_jumps_ = 0;
}

const char* to_string(SequenceVerdict v) {
  switch (v) {
    case SequenceVerdict::kAccepted: return "accepted";
    case SequenceVerdict::kJump: return "sequence jump beyond the window";
    case SequenceVerdict::kStampOff: return "stamp far from the plant time";
  }
  return "?";
}

}  // namespace ehs::services
