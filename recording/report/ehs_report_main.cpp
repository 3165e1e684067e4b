// ehs-report: reads recordings of ehs-sim and of the distributed rig
// (docs/recording.md) and reports on them.
//
//   ehs-report metrics FILE [--settle-time S] [--json]   Table 1 metrics M, mu, phi
//   ehs-report timing FILE                               per-hop counts, latency percentiles
//   ehs-report events FILE                               mode commands, acks, faults, lifecycle
//   ehs-report csv FILE --topic NAME --out F.csv         any record kind as CSV
//   ehs-report plot FILE --out-dir DIR                   tracking, estimates, disturbance, latency PNGs
//   ehs-report compare FILE FILE... --out F.png          tracking of several runs overlaid
//
// Exit status: 0 done, 1 the file or the plot failed, 2 bad command line.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "recording/record_kind.h"
#include "common/number_text.h"
#include "recording/recording.h"
#include "recording/recording_error.h"
#include "recording/report/csv_export.h"
#include "recording/report/event_log.h"
#include "recording/report/figures.h"
#include "recording/report/plot_data.h"
#include "recording/report/plot_runner.h"
#include "recording/report/recording_metrics.h"
#include "recording/report/timing_report.h"

namespace {

namespace rec = ehs::recording;
namespace report = ehs::recording::report;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kDefaultWidthPx = report::FigureSize::kDefaultWidthPx;
constexpr int kDefaultHeightPx = report::FigureSize::kDefaultHeightPx;
constexpr int kMinSizePx = 100;
constexpr int kMaxSizePx = 10000;

// Loads a recording; a truncated tail or skipped records are a warning, not an error.
rec::Recording load(const std::string& path) {
  rec::Recording r = rec::read_recording(path);
  if (!r.warning.empty()) std::cerr << "ehs-report: warning: " << r.warning << "\n";
  return r;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  return ehs::exact_number(v);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

void print_metrics(const rec::Recording& r, const report::RecordingMetrics& rm,
                   double settle_time_s, bool json) {
  const auto& m = rm.metrics;
  const char* position = rm.true_position ? "truth" : "sensor";
  const char* current = rm.applied_current ? "applied" : "requested";
  if (json) {
    std::cout << "{\"file\": " << json_string(r.path) << ", \"label\": " << json_string(report::label_of(r))
              << ", \"samples\": " << m.samples
              << ", \"max_error_mm\": " << json_number(m.max_error_mm)
              << ", \"mean_error_mm\": " << json_number(m.mean_error_mm)
              << ", \"phase_lag_deg\": " << json_number(m.phase_lag_deg)
              << ", \"settle_time_s\": " << json_number(settle_time_s)
              << ", \"max_error_after_settle_mm\": " << json_number(m.max_error_after_settle_mm)
              << ", \"max_abs_u_ma\": " << json_number(m.max_abs_u_ma)
              << ", \"saturated_percent\": " << json_number(m.saturated_percent)
              << ", \"position\": \"" << position << "\", \"current\": \"" << current << "\"}\n";
    return;
  }
  std::printf("%s (%s): M = %.4f mm, mu = %.5f mm, phi = %.4f deg, M after %g s = %.4f mm, "
              "max|u| = %.3f mA, saturated = %.2f %%\n",
              r.path.c_str(), report::label_of(r).c_str(), m.max_error_mm, m.mean_error_mm,
              m.phase_lag_deg, settle_time_s, m.max_error_after_settle_mm, m.max_abs_u_ma,
              m.saturated_percent);
  std::printf("  %llu samples; x1 from the %s; u %s", static_cast<unsigned long long>(m.samples),
              rm.true_position ? "ground truth" : "sensor (measured)", current);
  if (rm.skipped_no_position > 0) {
    std::printf("; %llu requests without a position skipped",
                static_cast<unsigned long long>(rm.skipped_no_position));
  }
  if (rm.skipped_duplicates > 0) {
    std::printf("; %llu duplicate requests skipped",
                static_cast<unsigned long long>(rm.skipped_duplicates));
  }
  std::printf("\n");
}

template <typename Writer>
void write_file(const std::string& path, Writer&& writer) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  writer(out);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ehs-report: metrics, timing, events, CSV and plots from EHS Rig recordings"};
  app.require_subcommand(1);

  std::string file;
  std::vector<std::string> files;
  double settle_time_s = report::MetricsOptions{}.settle_time_s;
  bool json = false;
  std::string topic;
  std::string out_file;
  std::string out_dir;
  std::vector<std::string> labels;
  int width = kDefaultWidthPx;
  int height = kDefaultHeightPx;
  report::PlotScript plot = report::default_plot_script();

  auto* metrics = app.add_subcommand("metrics", "Table 1 metrics (M, mu, phi) of the run");
  metrics->add_option("FILE", file, "Recording")->required();
  metrics->add_option("--settle-time", settle_time_s, "Start of the 'after the transient' window, s")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  metrics->add_flag("--json", json, "Print JSON");

  auto* timing = app.add_subcommand("timing", "Per-hop timing statistics and latency percentiles");
  timing->add_option("FILE", file, "Recording")->required();

  auto* events = app.add_subcommand("events", "Mode commands, acknowledgements, faults, lifecycle");
  events->add_option("FILE", file, "Recording")->required();

  std::string topics;
  for (const auto n : rec::data_kind_names()) topics += (topics.empty() ? "" : ", ") + std::string(n);
  auto* csv = app.add_subcommand("csv", "Export one topic (record kind) as CSV");
  csv->add_option("FILE", file, "Recording")->required();
  csv->add_option("--topic", topic, "One of: " + topics)->required();
  csv->add_option("--out", out_file, "CSV file to write ('-' = standard output)")->required();

  auto add_size = [&](CLI::App* sub) {
    sub->add_option("--width", width, "Image width, pixels")
        ->capture_default_str()
        ->check(CLI::Range(kMinSizePx, kMaxSizePx));
    sub->add_option("--height", height, "Image height, pixels")
        ->capture_default_str()
        ->check(CLI::Range(kMinSizePx, kMaxSizePx));
    sub->add_option("--python", plot.python, "Python with matplotlib")->capture_default_str();
    sub->add_option("--plot-script", plot.script, "The plotting script")->capture_default_str();
  };
  auto* plot_cmd = app.add_subcommand(
      "plot", "PNGs: tracking, parameter estimates, disturbance vs true load, latency histogram");
  plot_cmd->add_option("FILE", file, "Recording")->required();
  plot_cmd->add_option("--out-dir", out_dir, "Directory for the PNG files")->required();
  add_size(plot_cmd);

  auto* compare = app.add_subcommand("compare", "Overlay the tracking of several recordings");
  compare->add_option("FILES", files, "Recordings (e.g. PID, DRC and NARC of one condition)")
      ->required()
      ->expected(2, -1);
  compare->add_option("--out", out_file, "PNG file to write")->required();
  compare->add_option("--label", labels, "Legend entry per file (default: the header's label)");
  add_size(compare);

  CLI11_PARSE(app, argc, argv);

  try {
    if (metrics->parsed()) {
      const auto r = load(file);
      report::MetricsOptions options;
      options.settle_time_s = settle_time_s;
      print_metrics(r, report::tracking_metrics(r, options), settle_time_s, json);
    } else if (timing->parsed()) {
      report::print_timing(std::cout, load(file));
    } else if (events->parsed()) {
      const auto r = load(file);
      report::print_events(std::cout, r, report::events(r));
    } else if (csv->parsed()) {
      const auto kind = rec::kind_from_name(topic);
      if (!kind || *kind == rec::Record::kHeader) {
        std::cerr << "ehs-report: unknown topic '" << topic << "'; known topics: " << topics << "\n";
        return kExitUsage;
      }
      const auto r = load(file);
      std::size_t rows = 0;
      if (out_file == "-") {
        rows = report::write_csv(r, *kind, std::cout);
      } else {
        write_file(out_file, [&](std::ostream& out) { rows = report::write_csv(r, *kind, out); });
      }
      std::cerr << "ehs-report: " << rows << " '" << topic << "' records written\n";
    } else if (plot_cmd->parsed()) {
      report::plot_recording(plot, load(file), out_dir, {width, height});
    } else if (compare->parsed()) {
      if (!labels.empty() && labels.size() != files.size()) {
        std::cerr << "ehs-report: compare: " << labels.size() << " labels for " << files.size()
                  << " files; give one --label per file or none\n";
        return kExitUsage;
      }
      std::vector<rec::Recording> runs;
      for (const auto& f : files) runs.push_back(load(f));
      report::plot_comparison(plot, runs, labels, out_file, {width, height});
    }
  } catch (const rec::RecordingError& e) {
    std::cerr << "ehs-report: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "ehs-report: " << e.what() << "\n";
    return kExitFailure;
  }
  return 0;
}
