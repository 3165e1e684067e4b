#pragma once
// Everything known about one control period of a run, whoever ran it
// (ehs-sim in one process, the rig from its processes' records), for traces,
// recordings and metrics. The order of a period: sim/closed_loop.h.

#include <cstdint>
#include <functional>

#include "controller/control_output.h"
#include "controller/filtered_state.h"
#include "controller/reference_sample.h"
#include "plant_sim/plant_state.h"
#include "plant_sim/sensor_sample.h"

namespace ehs::run {

struct LoopSample {
  std::uint64_t k = 0;
  double t = 0.0;
  control::ReferenceSample reference;
  plant::PlantState truth;        // true plant state at t_k
  double load_force_n = 0.0;      // true fL at t_k
  double true_xb3 = 0.0;          // true (A1 p1 - A2 p2)/m
  plant::SensorSample sensor;
  control::FilteredState filtered;
  control::ControlOutput control;
  double u_applied_ma = 0.0;      // what the plant holds over [t_k, t_k + T)
};

using SampleCallback = std::function<void(const LoopSample&)>;

// Start of the "after the transient" error window of the metrics, s.
inline constexpr double kDefaultSettleTimeS = 1.0;

}  // namespace ehs::run
