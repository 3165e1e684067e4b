#pragma once
// The conditioned measurement the controller acts on, produced by the sensor
// filter (controller/sensor_filter.h) from a plant_sim SensorSample.

#include <cstdint>

namespace ehs::control {

struct FilteredState {
  std::uint64_t seq = 0;   // sequence number of the sensor sample it came from
  double t = 0.0;          // plant time of that sample, s
  double x1 = 0.0;         // position, m
  double x2 = 0.0;         // velocity, m/s
  double p1 = 0.0;         // low-passed cap-side pressure, Pa
  double p2 = 0.0;         // low-passed rod-side pressure, Pa
};

}  // namespace ehs::control
