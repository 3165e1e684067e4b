#pragma once
// Signal conditioning between the plant's sensors and the controller, as the
// paper's measurement chain has it: position and velocity pass through, both
// chamber pressures go through a first-order low-pass (10 Hz by default).
// Runs in the ehs-filter process in the rig, in-line in ehs-sim.

#include "controller/filtered_state.h"
#include "controller/low_pass_filter.h"
#include "idl/ehs_config.pb.h"
#include "plant_sim/sensor_sample.h"

namespace ehs::control {

class SensorFilter {
 public:
  SensorFilter(const config::FilterParams& params, double sample_time_s);

  FilteredState filter(const plant::SensorSample& sample);
  void reset();

 private:
  bool pressure_filter_enabled_;
  LowPassFilter p1_;
  LowPassFilter p2_;
};

}  // namespace ehs::control
