#include "supervisor/current_saturation.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ehs::supervisor {

CurrentSaturation::CurrentSaturation(double limit_ma) : limit_ma_(limit_ma) {
  if (!std::isfinite(limit_ma) || limit_ma <= 0.0) {
    throw std::invalid_argument("current limit must be finite and > 0 mA, got " +
                                std::to_string(limit_ma));
  }
}

}  // namespace ehs::supervisor
