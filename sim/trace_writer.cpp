#include "sim/trace_writer.h"

#include <cstdio>
#include <ostream>

#include "common/number_text.h"

namespace ehs::sim {

TraceWriter::TraceWriter(std::ostream& out) : out_(out) {
  out_ << "t,xd,x1,x2,p1,p2,u,u_request,z1,z2,z3,dhat,k3,xb3dot_hat,"
          "a1,a2,a_g3,a3,a4,a5,a6,a7,a8,fL,xb3_true,x1_meas,x2_meas,p1_filt,p2_filt,spool\n";
}

void TraceWriter::write(const LoopSample& s) {
  const auto& tel = s.control.telemetry;
  const double values[] = {s.t, s.reference.xd, s.truth.x1, s.truth.x2, s.truth.p1, s.truth.p2,
                           s.u_applied_ma, s.control.u_ma, tel.z1, tel.z2, tel.z3, tel.dhat,
                           tel.k3, tel.xb3dot_hat, tel.theta[0], tel.theta[1], tel.theta[2],
                           tel.theta[3], tel.theta[4], tel.theta[5], tel.theta[6], tel.theta[7],
                           tel.theta[8], s.load_force_n, s.true_xb3, s.sensor.x1, s.sensor.x2,
                           s.filtered.p1, s.filtered.p2, s.truth.spool_ma};
  bool first = true;
  for (double v : values) {
    if (!first) out_ << ',';
    out_ << ExactNumber(v).c_str();
    first = false;
  }
  out_ << '\n';
}

}  // namespace ehs::sim
