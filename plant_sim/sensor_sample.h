#pragma once
// What the plant's sensors deliver once per sample period (1 kHz): exactly what
// a real actuator driver would publish, so a real rig's I/O can replace the
// simulator without touching anything downstream.

#include <cstdint>

namespace ehs::plant {

struct SensorSample {
  std::uint64_t seq = 0;   // sample index k, starting at 0
  double t = 0.0;          // plant time of the sample, s (k * T)
  double x1 = 0.0;         // piston position from mid-stroke, m (+ = extending)
  double x2 = 0.0;         // piston velocity, m/s
  double p1 = 0.0;         // cap-side chamber pressure, Pa
  double p2 = 0.0;         // rod-side chamber pressure, Pa
};

}  // namespace ehs::plant
