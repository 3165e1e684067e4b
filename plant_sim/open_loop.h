#pragma once
// Open-loop mode: drive the plant with a valve-current sequence and record
// its trace (valve step tests, system identification; issue 2).
//
// Input CSV: columns t (s), u (mA), one sample per line; an optional first
// line of column names; blank lines and lines starting with '#' are skipped.
// Times are finite, >= 0 and strictly increasing; u is finite with
// |u| <= the scenario's controller.current_limit_ma. Anything else throws
// InputError naming the file, the line and the value.
//
// u(t) is piecewise constant from each row's time (u = 0, valve centred,
// before the first row). The plant samples it with a zero-order hold at the
// scenario's sample time T: u_k = u(k*T), held over [k*T, (k+1)*T). The run
// covers k*T for k = 0 .. floor(t_last/T), t_last the last row's time.
//
// Trace CSV, one row per sample k, state at t = k*T before the step:
//   t,u,x1,x2,p1,p2,spool,fL      (s, mA, m, m/s, Pa, Pa, mA, N)
// Numbers are printed in the shortest form that reads back exactly, so the
// same inputs give byte-identical traces.

#include <iosfwd>
#include <string>
#include <vector>

#include "idl/ehs_config.pb.h"
#include "plant_sim/input_error.h"

namespace ehs::plant {

struct ValveSequence {
  std::vector<double> t_s;   // strictly increasing
  std::vector<double> u_ma;  // same length
};

// Parses CSV text from `in`; `origin` names it in errors (usually the path).
ValveSequence parse_valve_csv(std::istream& in, const std::string& origin,
                              double current_limit_ma);

// Reads a file; an unreadable file is an InputError too.
ValveSequence read_valve_csv(const std::string& path, double current_limit_ma);

// Runs scenario.plant / scenario.load under u and writes the trace.
void run_open_loop(const config::Scenario& scenario, const ValveSequence& u,
                   std::ostream& trace_out);

// The CLI's entry point: read_valve_csv with the scenario's current limit, then run.
void run_open_loop(const config::Scenario& scenario, const std::string& input_csv,
                   std::ostream& trace_out);

}  // namespace ehs::plant
