#include "recording/report/table1_figures.h"

#include "recording/run_recording.h"
#include "recording/report/figures.h"

namespace ehs::recording::report {

std::vector<std::string> table1_recording_files(const std::vector<run::Table1Case>& cases,
                                                const std::string& dir) {
  std::vector<std::string> files;
  files.reserve(cases.size());
  for (const run::Table1Case& c : cases) {
    files.push_back(dir + "/" + c.scenario.name() + "_" + c.law + (c.noisy ? "_noise" : "") +
                    ".mcap");
  }
  return files;
}

void write_table1_figures(const std::vector<run::Table1Case>& cases,
                          const std::vector<std::string>& files, const std::string& dir) {
  const PlotScript plot = default_plot_script();
  for (const bool noisy : {false, true}) {
    for (int condition = 1; condition <= 3; ++condition) {
      std::vector<Recording> runs;
      std::string stem;
      for (std::size_t i = 0; i < cases.size(); ++i) {
        if (cases[i].noisy != noisy || cases[i].condition != condition) continue;
        runs.push_back(read_recording(files[i]));
        stem = cases[i].scenario.name() + (noisy ? "_noise" : "");
        if (cases[i].law == "narc") {
          plot_recording(plot, runs.back(), dir + "/" + stem + "_narc", {});
        }
      }
      if (!runs.empty()) plot_comparison(plot, runs, {}, dir + "/" + stem + "_compare.png", {});
    }
  }
}

}  // namespace ehs::recording::report
