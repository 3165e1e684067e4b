#include "common/output_file.h"
#include "recording/report/figures.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "recording/report/plot_data.h"

namespace ehs::recording::report {
namespace {

// A scratch directory for the CSV files handed to the plot script.
class ScratchDir {
 public:
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp != nullptr ? tmp : "/tmp") + "/ehs-report.XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr) {
      throw std::runtime_error("cannot create a scratch directory " + tmpl);
    }
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ScratchDir(ScratchDir&&) = delete;
  ScratchDir& operator=(ScratchDir&&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

std::filesystem::path own_executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

PlotScript default_plot_script() {
  PlotScript plot;
  if (const char* env = std::getenv("EHS_PLOT_SCRIPT"); env != nullptr && *env != '\0') {
    plot.script = env;
    return plot;
  }
  const auto installed = own_executable_dir() / ".." / "share" / "ehs-rig" / "ehs_plot.py";
  std::error_code ec;
  plot.script = std::filesystem::exists(installed, ec) ? installed.lexically_normal().string()
                                                       : std::string(EHS_REPORT_PLOT_SCRIPT);
  return plot;
}

std::string label_of(const Recording& r) {
  if (!r.info.label.empty()) return r.info.label;
  if (!r.info.controller.empty()) return r.info.controller;
  return std::filesystem::path(r.path).filename().string();
}

void plot_recording(const PlotScript& plot, const Recording& r, const std::string& out_dir,
                    const FigureSize& size) {
  ScratchDir tmp;
  write_file(tmp.file("series.csv"), [&](std::ostream& o) { write_plot_series(r, o); });
  write_file(tmp.file("params.csv"), [&](std::ostream& o) { write_parameter_table(r, o); });
  write_file(tmp.file("latency.csv"), [&](std::ostream& o) { write_loop_latencies(r, o); });
  std::filesystem::create_directories(out_dir);
  run_plot_script(plot, {"plot", "--series", tmp.file("series.csv"), "--params",
                         tmp.file("params.csv"), "--latency", tmp.file("latency.csv"), "--out-dir",
                         out_dir, "--width", std::to_string(size.width_px), "--height",
                         std::to_string(size.height_px), "--title", label_of(r)});
}

void plot_comparison(const PlotScript& plot, const std::vector<Recording>& runs,
                     const std::vector<std::string>& labels, const std::string& out_png,
                     const FigureSize& size) {
  if (!labels.empty() && labels.size() != runs.size()) {
    throw std::invalid_argument("compare: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(runs.size()) +
                                " recordings; give one label per recording or none");
  }
  ScratchDir tmp;
  std::vector<std::string> args = {"compare", "--out", out_png, "--width",
                                   std::to_string(size.width_px), "--height",
                                   std::to_string(size.height_px)};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string series = tmp.file("series" + std::to_string(i) + ".csv");
    write_file(series, [&](std::ostream& o) { write_plot_series(runs[i], o); });
    args.insert(args.end(),
                {"--series", series, "--label", labels.empty() ? label_of(runs[i]) : labels[i]});
  }
  const auto parent = std::filesystem::path(out_png).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  run_plot_script(plot, args);
}

}  // namespace ehs::recording::report
