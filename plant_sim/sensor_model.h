#pragma once
// The rig's sensors, sampled once per control period (1 kHz):
//
//   y = q * round((x + n) / q),   n ~ N(0, sigma^2) when noise is enabled
//
// for each of x1, x2, p1, p2 (quantisation only when its step q > 0). The noise
// comes from a std::mt19937_64 seeded from the config through the exact
// ziggurat sampler (ziggurat_normal.h: a few ns per variate, the sensor model
// runs once per sample of every simulated run), drawn in the fixed order
// x1, x2, p1, p2 on every sample, so the same seed gives the same samples.
// Time and sequence number are arguments; the model never reads a clock.

#include <cstdint>
#include <random>

#include "idl/ehs_config.pb.h"
#include "plant_sim/plant_state.h"
#include "plant_sim/sensor_sample.h"
#include "plant_sim/ziggurat_normal.h"

namespace ehs::plant {

class SensorModel {
 public:
  explicit SensorModel(const config::SensorModel& cfg);

  // Restarts the noise sequence from the configured seed.
  void reset();

  // The measurement of plant state s at plant time t, sample index seq.
  SensorSample sample(const PlantState& s, double t, std::uint64_t seq);

 private:
  struct Channel {
    double sigma;
    double quantum;
  };
  double measure(double x, const Channel& c);

  bool noise_enabled_;
  std::uint64_t seed_;
  Channel position_;
  Channel velocity_;
  Channel pressure_;
  std::mt19937_64 rng_;
  ZigguratNormal normal_;
};

}  // namespace ehs::plant
