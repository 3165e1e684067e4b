#include "plant_sim/sensor_model.h"

#include <cmath>

namespace ehs::plant {

SensorModel::SensorModel(const config::SensorModel& cfg)
    : noise_enabled_(cfg.noise_enabled()),
      seed_(cfg.seed()),
      position_{cfg.position_noise_sigma_m(), cfg.position_quantum_m()},
      velocity_{cfg.velocity_noise_sigma_m_per_s(), cfg.velocity_quantum_m_per_s()},
      pressure_{cfg.pressure_noise_sigma_pa(), cfg.pressure_quantum_pa()},
      rng_(seed_) {}

void SensorModel::reset() {
  rng_.seed(seed_);  // the ziggurat sampler keeps no state of its own
}

double SensorModel::measure(double x, const Channel& c) {
  // Drawn even when sigma = 0 so every channel keeps its place in the sequence.
  if (noise_enabled_) x += c.sigma * normal_(rng_);
  if (c.quantum > 0.0) x = c.quantum * std::round(x / c.quantum);
  return x;
}

SensorSample SensorModel::sample(const PlantState& s, double t, std::uint64_t seq) {
  SensorSample out;
  out.seq = seq;
  out.t = t;
  out.x1 = measure(s.x1, position_);
  out.x2 = measure(s.x2, velocity_);
  out.p1 = measure(s.p1, pressure_);
  out.p2 = measure(s.p2, pressure_);
  return out;
}

}  // namespace ehs::plant
