#pragma once
// Per-sample trace of a closed-loop run as CSV, every number printed with 17
// significant digits so a trace is an exact record (same config + seed =>
// byte-identical file).

#include <iosfwd>

#include "sim/closed_loop.h"

namespace ehs::sim {

class TraceWriter {
 public:
  explicit TraceWriter(std::ostream& out);
  void write(const LoopSample& s);

 private:
  std::ostream& out_;
};

}  // namespace ehs::sim
