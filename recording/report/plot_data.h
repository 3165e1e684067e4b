#pragma once
// The CSV files the plotting script reads (recording/report/ehs_plot.py):
//   series     per valve request (each seq once, file order):
//              t, xd, x1, e_mm, u_ma, dhat, d_true, theta_0..theta_8
//              x1 as in recording_metrics.h (truth, else sensor); u applied if
//              recorded, else requested; d_true empty without ground truth
//   parameters index, nominal, min, max, truth (the ehs_parameters metadata)
//   latency    latency_us: the loop latency of every stamped valve command

#include <cstddef>
#include <iosfwd>

#include "recording/run_recording.h"

namespace ehs::recording::report {

// Returns the rows written; throws std::runtime_error naming the file when it
// has no valve requests (there is nothing to plot).
std::size_t write_plot_series(const Recording& recording, std::ostream& out);
void write_parameter_table(const Recording& recording, std::ostream& out);
std::size_t write_loop_latencies(const Recording& recording, std::ostream& out);

}  // namespace ehs::recording::report
