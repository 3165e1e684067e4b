#pragma once
// The recordings and figures of `ehs-sim table1 --record-dir DIR` and
// `ehs-rig table1 --record-dir DIR`, named and grouped the same way so the two
// directories can be compared file by file. Drawing is figures.h's.

#include <string>
#include <vector>

#include "run/table1_case.h"

namespace ehs::recording::report {

// DIR/<scenario>_<law>[_noise].mcap for every case, in case order.
std::vector<std::string> table1_recording_files(const std::vector<run::Table1Case>& cases,
                                                const std::string& dir);

// Per condition and noise case: DIR/<scenario>[_noise]_compare.png (PID, DRC
// and NARC overlaid) and the full figure set of the NARC run in
// DIR/<scenario>[_noise]_narc/. Throws RecordingError or PlotError.
void write_table1_figures(const std::vector<run::Table1Case>& cases,
                          const std::vector<std::string>& files, const std::string& dir);

}  // namespace ehs::recording::report
