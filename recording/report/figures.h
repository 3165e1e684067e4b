#pragma once
// The figures of a run and of a comparison, drawn by the plotting script from
// CSV exports of the recordings (shared by ehs-report and ehs-sim/ehs-rig table1):
//   plot_recording:  tracking, tracking error, parameter estimates with their
//                    bounds, disturbance estimate vs true load, latency histogram
//   plot_comparison: the tracking error of several runs overlaid (Figures 2-7)

#include <string>
#include <vector>

#include "recording/run_recording.h"
#include "recording/report/plot_runner.h"

namespace ehs::recording::report {

struct FigureSize {
  static constexpr int kDefaultWidthPx = 1200;
  static constexpr int kDefaultHeightPx = 800;
  int width_px = kDefaultWidthPx;
  int height_px = kDefaultHeightPx;
};

// The plotting script: $EHS_PLOT_SCRIPT, else the installed copy
// (<prefix>/share/ehs-rig/ehs_plot.py next to <prefix>/bin), else the source tree's.
PlotScript default_plot_script();

// The legend label of a recording: its run metadata's label, law, or file name.
std::string label_of(const Recording& r);

void plot_recording(const PlotScript& plot, const Recording& r, const std::string& out_dir,
                    const FigureSize& size);

// `labels` empty = each recording's label_of(); else one per recording.
void plot_comparison(const PlotScript& plot, const std::vector<Recording>& runs,
                     const std::vector<std::string>& labels, const std::string& out_png,
                     const FigureSize& size);

}  // namespace ehs::recording::report
