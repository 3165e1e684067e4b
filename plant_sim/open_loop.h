#pragma once
// Open-loop mode: drive the plant with a valve-current sequence and record
// its trace (valve step tests, system identification).
//
// Input CSV, one sample per line; blank lines and lines starting with '#' are
// skipped. A first line without a number is the header: the columns named t
// (s) and u (mA) are read, in any order, other columns are ignored; a header
// without t or u, or with one of them twice, is refused. Without a header the
// columns are t,u. Times are finite, >= 0, strictly increasing and on the
// sample grid (multiples of the scenario's T, within 1e-9 T: the plant cannot
// apply a change between samples, so an off-grid time is refused rather than
// moved); u is finite with |u| <= the supervisor's current_limit_ma. Anything
// else throws InputError naming the file, the line and the value.
//
// u(t) is piecewise constant from each row's time; before the first row u = 0
// (valve centred), and a first row after t = 0 is stated in a warning. The plant
// holds u_k = u(k*T) over [k*T, (k+1)*T). The run covers k*T for
// k = 0 .. t_last/T, t_last the last row's time.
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
  std::vector<double> t_s;   // strictly increasing, multiples of T
  std::vector<double> u_ma;  // same length
  std::vector<std::string> warnings;  // "u.csv:2: the first row is at t = 0.5 s: ..."
};

// Parses CSV text from `in`; `origin` names it in errors (usually the path).
ValveSequence parse_valve_csv(std::istream& in, const std::string& origin,
                              double current_limit_ma, double sample_time_s);

// Reads a file; an unreadable file is an InputError too.
ValveSequence read_valve_csv(const std::string& path, double current_limit_ma,
                             double sample_time_s);

// Runs scenario.plant / scenario.load under u and writes the trace. Throws
// std::invalid_argument for a time off the sample grid.
void run_open_loop(const config::Scenario& scenario, const ValveSequence& u,
                   std::ostream& trace_out);

}  // namespace ehs::plant
