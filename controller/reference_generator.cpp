#include "controller/reference_generator.h"

#include "common/math_constants.h"
#include "controller/smooth_step.h"

#include <algorithm>
#include <cmath>

namespace ehs::control {
namespace {
}

ReferenceGenerator::ReferenceGenerator(const config::Reference& ref) {
  const auto add = [this](const config::SineReference& s) {
    sines_.push_back({s.amplitude_m(), kTwoPi * s.frequency_hz(), s.phase_rad(), s.offset_m()});
  };
  switch (ref.kind_case()) {
    case config::Reference::kPointToPoint:
      kind_ = Kind::kPointToPoint;
      move_ = ref.point_to_point();
      break;
    case config::Reference::kMultiSine:
      for (const auto& s : ref.multi_sine().component()) add(s);
      if (!ref.multi_sine().component().empty()) {
        fundamental_hz_ = ref.multi_sine().component(0).frequency_hz();
      }
      break;
    case config::Reference::kSine:
      add(ref.sine());
      fundamental_hz_ = ref.sine().frequency_hz();
      break;
    case config::Reference::KIND_NOT_SET:
      // The paper's reference (the schema defaults of SineReference).
      add(config::SineReference());
      fundamental_hz_ = config::SineReference().frequency_hz();
      break;
  }
}

ReferenceSample ReferenceGenerator::at(double t) const {
  ReferenceSample r;
  if (kind_ == Kind::kPointToPoint) {
    const double tm = move_.move_time_s();
    const double dx = move_.end_m() - move_.start_m();
    const SmoothStep m = smooth_step7((t - move_.start_time_s()) / tm);
    r.xd = move_.start_m() + dx * m.s;
    r.xd1 = dx * m.ds / tm;
    r.xd2 = dx * m.d2s / (tm * tm);
    r.xd3 = dx * m.d3s / (tm * tm * tm);
    return r;
  }
  for (const Sine& s : sines_) {
    const double arg = s.omega * t + s.phase;
    const double sn = std::sin(arg), cs = std::cos(arg);
    const double w = s.omega;
    r.xd += s.offset + s.amplitude * sn;
    r.xd1 += s.amplitude * w * cs;
    r.xd2 -= s.amplitude * w * w * sn;
    r.xd3 -= s.amplitude * w * w * w * cs;
  }
  return r;
}

}  // namespace ehs::control
