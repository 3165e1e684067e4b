#include "plant_sim/ziggurat_normal.h"

#include <cmath>

#include "common/math_constants.h"

namespace ehs::plant {
namespace {


double f(double x) { return std::exp(-0.5 * x * x); }

ZigguratNormal::Tables build() {
  ZigguratNormal::Tables t;
  const double r = ZigguratNormal::kR;
  // Base layer: the rectangle [0, r] x [0, f(r)] plus the tail beyond r.
  t.v = r * f(r) + std::sqrt(0.5 * kPi) * std::erfc(r / std::sqrt(2.0));
  t.x[0] = t.v / f(r);
  t.x[1] = r;
  // Layer i spans heights f(x[i]) to f(x[i+1]) with width x[i] and area v.
  for (int i = 1; i < ZigguratNormal::kLayers; ++i) {
    const double top = f(t.x[i]) + t.v / t.x[i];
    // The top layer closes at f = 1 (r makes it so to ~1e-13 of v).
    t.x[i + 1] = top < 1.0 ? std::sqrt(-2.0 * std::log(top)) : 0.0;
  }
  t.x[ZigguratNormal::kLayers] = 0.0;
  for (int i = 0; i <= ZigguratNormal::kLayers; ++i) t.f[i] = f(t.x[i]);
  return t;
}

}  // namespace

const ZigguratNormal::Tables& ZigguratNormal::tables() {
  static const Tables t = build();
  return t;
}

}  // namespace ehs::plant
