#include "supervisor/fallback_position_hold.h"

#include <algorithm>

namespace ehs::supervisor {

double FallbackPositionHold::command(double x_hold, double x1, double x2) const {
  return std::clamp(kp_ * (x_hold - x1) - kd_ * x2, -limit_, limit_);
}

}  // namespace ehs::supervisor
