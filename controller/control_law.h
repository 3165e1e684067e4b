#pragma once
// One interface for every control law (ros2_control style): the owner (ehs-sim
// or the controller service) calls update() once per sample with the filtered
// measurement and the reference, and may swap laws at a sample boundary.
// Laws never read the clock: time arrives in the arguments.


#include "controller/control_output.h"
#include "controller/filtered_state.h"
#include "controller/reference_sample.h"

namespace ehs::control {

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;

  // Back to the initial internal state (integrators, estimates, observers).
  virtual void reset() = 0;

  // One control period: dt_s is the sample time T.
  virtual ControlOutput update(const FilteredState& x, const ReferenceSample& ref, double dt_s) = 0;

  // Bumpless take-over while running: initialise the internal state from the
  // current measurement, reference and the valve current applied last, so the
  // first update continues from u_applied_ma instead of jumping.
  virtual void take_over(const FilteredState& x, const ReferenceSample& ref, double u_applied_ma) = 0;
};

}  // namespace ehs::control
