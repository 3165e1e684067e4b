#include "recording/flush_policy.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ehs::recording {

void FlushPolicy::validate() const {
  if (max_records == 0) {
    throw std::invalid_argument("flush policy: max_records must be at least 1, got 0");
  }
  if (!std::isfinite(max_sample_time_s) || max_sample_time_s <= 0.0) {
    throw std::invalid_argument(
        "flush policy: max_sample_time_s must be a positive number of seconds, got " +
        std::to_string(max_sample_time_s));
  }
}

}  // namespace ehs::recording
