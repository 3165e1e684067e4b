#pragma once
// What the controller asks the supervisor to put on the valve, for one sample.

#include <cstdint>

namespace ehs::supervisor {

struct ValveRequest {
  double u_ma = 0.0;       // requested valve current, mA
  std::uint64_t seq = 0;   // seq of the sensor sample it answers
  double t = 0.0;          // plant time of that sensor sample, s
};

}  // namespace ehs::supervisor
