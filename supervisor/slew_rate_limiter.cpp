#include "supervisor/slew_rate_limiter.h"

namespace ehs::supervisor {

SlewRateLimiter::SlewRateLimiter(const config::SlewRateLimit& config)
    : enabled_(config.enabled()), max_rate_ma_per_s_(config.max_rate_ma_per_s()) {}

}  // namespace ehs::supervisor
