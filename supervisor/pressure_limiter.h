#pragma once
// Chamber pressure limits (PressureLimit in idl/ehs_supervisor.proto).
// u > 0 feeds chamber 1 from the supply and drains chamber 2 to the return
// (model doc eq. 3), so:
//   p1 >= p_max or p2 < p_min  ->  u <= 0
//   p2 >= p_max or p1 < p_min  ->  u >= 0
// Both at once -> u = 0. A NaN u_ma or non-finite pressures give 0 mA (limited).

#include "idl/ehs_supervisor.pb.h"
#include "supervisor/limited_value.h"

namespace ehs::supervisor {

class PressureLimiter {
 public:
  explicit PressureLimiter(const config::PressureLimit& config);

  LimitedValue enforce(double u_ma, double p1_pa, double p2_pa) const;

 private:
  bool enabled_;
  double max_pa_;
  double min_pa_;
};

}  // namespace ehs::supervisor
