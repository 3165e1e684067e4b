#include "supervisor/pressure_limiter.h"

namespace ehs::supervisor {

PressureLimiter::PressureLimiter(const config::PressureLimit& config)
    : enabled_(config.enabled()),
      max_pa_(config.max_pressure_pa()),
      min_pa_(config.min_pressure_pa()) {}

}  // namespace ehs::supervisor
