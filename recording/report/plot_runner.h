#pragma once
// Runs the plotting script (recording/report/ehs_plot.py) with Debian's
// python3, which has python3-matplotlib; a `python3` earlier on PATH may be a
// build without it, so the interpreter is a full path.

#include <string>
#include <vector>

namespace ehs::recording::report {

struct PlotScript {
  static constexpr const char* kDefaultPython = "/usr/bin/python3";
  std::string python = kDefaultPython;
  std::string script;  // path of ehs_plot.py
};

// Runs `python script args...` (no shell) and waits. Throws std::runtime_error
// saying what failed: the interpreter or script missing, or the script's exit
// status (its own message went to stderr).
void run_plot_script(const PlotScript& plot, const std::vector<std::string>& args);

}  // namespace ehs::recording::report
