#pragma once
// PID position controller, the paper's baseline (model doc section 3):
//   e = xd - x1 (m),  u = Kp e + Ki int(e) + Kd de_f/dt  (mA)
// The derivative is a backward difference through a first-order low-pass
// (corner derivative_filter_hz) so sensor noise is not amplified without bound.
// Anti-windup by conditional integration: while the output is saturated the
// integrator does not integrate in the direction that deepens the saturation.

#include "controller/control_law.h"
#include "controller/low_pass_filter.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

class PidController final : public ControlLaw {
 public:
  PidController(const config::PidGains& gains, double current_limit_ma, double sample_time_s);

  void reset() override;
  ControlOutput update(const FilteredState& x, const ReferenceSample& ref, double dt_s) override;
  void take_over(const FilteredState& x, const ReferenceSample& ref, double u_applied_ma) override;

 private:
  config::PidGains gains_;
  double limit_ma_;
  LowPassFilter derivative_;
  double integral_ = 0.0;   // int(e) dt, m s
  double last_error_ = 0.0;
  bool has_last_error_ = false;
};

}  // namespace ehs::control
