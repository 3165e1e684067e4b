#pragma once
// What a limiter returns: the value it lets through and whether it changed it
// (the supervisor counts the samples each limiter acted on).

namespace ehs::supervisor {

struct LimitedValue {
  double u_ma = 0.0;
  bool limited = false;
};

}  // namespace ehs::supervisor
