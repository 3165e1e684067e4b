#pragma once
// The paper's Table 1 experiment: 3 laws x 3 conditions, each noise-free and
// with the standard sensor noise. Shared by `ehs-sim table1` and
// `ehs-rig table1` (which runs the same cases through the distributed rig).

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "idl/ehs_config.pb.h"
#include "run/table1_case.h"
#include "run/tracking_metrics.h"

namespace ehs::sim {

using run::Table1Case;
using run::TrackingMetrics;

struct Table1Entry {
  int condition = 0;
  std::string condition_name;
  std::string law;
  bool noisy = false;
  TrackingMetrics metrics;
};

// The shipped condition files (configs/condition{1,2,3}_*.pbtxt).
const std::vector<std::string>& table1_condition_files();

// Loads the three conditions, applies the gains preset (a name such as
// "stable" / "paper" resolved in configs/gains/, or a path), and expands the
// 18 cases in a fixed order. Throws config::ConfigError on bad files.
std::vector<Table1Case> table1_cases(const std::string& gains_preset);

// Runs the cases on up to `threads` threads (0 = hardware concurrency) with
// `runner` (ehs-sim: run_closed_loop). The order of the result is the order of
// the cases whatever the scheduling. A runner that throws stops the table: no
// further case starts, and the first exception is rethrown once the running
// ones end.
using Table1Runner = std::function<TrackingMetrics(const Table1Case&)>;
std::vector<Table1Entry> run_table1(const std::vector<Table1Case>& cases, const Table1Runner& runner,
                                    unsigned threads);

// A fixed-width table beside the paper's values, and the same as JSON.
void print_table1(std::ostream& out, const std::vector<Table1Entry>& entries);
void print_table1_json(std::ostream& out, const std::vector<Table1Entry>& entries);

}  // namespace ehs::sim
