#include "supervisor/stroke_limiter.h"

namespace ehs::supervisor {

StrokeLimiter::StrokeLimiter(const config::StrokeLimit& config)
    : enabled_(config.enabled()),
      min_m_(config.min_position_m()),
      max_m_(config.max_position_m()),
      a_brake_(config.braking_deceleration_m_per_s2()),
      t_reaction_(config.reaction_time_s()),
      i_brake_(config.braking_current_ma()),
      band_m_(config.push_out_band_m()) {}

}  // namespace ehs::supervisor
