#pragma once
// The supervisor's own conservative law for the POSITION_HOLD safe state
// (FallbackHold in idl/ehs_supervisor.proto):
//   u = clamp(kp*(x_hold - x1) - kd*x2, -limit, +limit)
// x_hold is the position measured when the safe state was entered. P on the
// position with velocity damping, a small current limit so holding never
// moves the piston fast. The result still passes the stroke, pressure and
// current limits.

#include "idl/ehs_supervisor.pb.h"

namespace ehs::supervisor {

class FallbackPositionHold {
 public:
  explicit FallbackPositionHold(const config::FallbackHold& config)
      : kp_(config.kp_ma_per_m()), kd_(config.kd_ma_s_per_m()), limit_(config.current_limit_ma()) {}

  double command(double x_hold_m, double x1_m, double x2_m_per_s) const;

 private:
  double kp_;
  double kd_;
  double limit_;
};

}  // namespace ehs::supervisor
