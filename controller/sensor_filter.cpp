#include "controller/sensor_filter.h"

#include "common/math_constants.h"

namespace ehs::control {
namespace {
}

SensorFilter::SensorFilter(const config::FilterParams& params, double sample_time_s)
    : pressure_filter_enabled_(params.pressure_filter_enabled()),
      p1_(kTwoPi * params.pressure_cutoff_hz(), sample_time_s),
      p2_(kTwoPi * params.pressure_cutoff_hz(), sample_time_s) {}

FilteredState SensorFilter::filter(const plant::SensorSample& s) {
  FilteredState f;
  f.seq = s.seq;
  f.t = s.t;
  f.x1 = s.x1;
  f.x2 = s.x2;
  f.p1 = pressure_filter_enabled_ ? p1_.update(s.p1) : s.p1;
  f.p2 = pressure_filter_enabled_ ? p2_.update(s.p2) : s.p2;
  return f;
}

void SensorFilter::reset() {
  p1_.reset();
  p2_.reset();
}

}  // namespace ehs::control
