// ehs-report: reads recordings of ehs-sim and of the distributed rig
// (docs/recording.md) and reports on them.
//
//   ehs-report metrics FILE [--settle-time S] [--json]   Table 1 metrics M, mu, phi
//   ehs-report timing FILE                               per-hop counts, latency percentiles
//   ehs-report events FILE                               mode commands, acks, faults, lifecycle
//   ehs-report csv FILE --topic NAME --out F.csv         any topic as CSV
//   ehs-report json FILE --out F.jsonl                   every message, every field, JSON lines
//   ehs-report info FILE                                 run metadata, messages per topic, time range
//   ehs-report plot FILE --out-dir DIR                   tracking, estimates, disturbance, latency PNGs
//   ehs-report compare FILE FILE... --out F.png          tracking of several runs overlaid
//
// Exit status: 0 done, 1 the file or the plot failed or a metric is not
// finite, 2 bad command line.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/output_file.h"
#include "common/number_text.h"
#include "recording/run_recording.h"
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

// Loads a recording; a lost tail (writer killed) is a warning, not an error.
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

// What is in the file: the run, then per channel the messages in the data
// (and the summary's count when they differ), the log-time range, the chunks.
void print_info(const rec::Recording& r) {
  std::printf("%s: %s, source %s, clock %s, law %s, gains %s, label '%s', %s\n", r.path.c_str(),
              r.info.software_version.c_str(), r.info.source.c_str(), r.info.clock.c_str(),
              r.info.controller.c_str(), r.info.gains_preset.c_str(), r.info.label.c_str(),
              r.file.complete ? "complete" : "INCOMPLETE (no summary)");
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t first = 0, last = 0;
  for (const auto& m : r.file.messages) {
    if (counts.empty() || m.log_time_ns < first) first = m.log_time_ns;
    if (counts.empty() || m.log_time_ns > last) last = m.log_time_ns;
    ++counts[m.channel_id];
  }
  for (const auto& [id, c] : r.file.channels) {
    const std::uint64_t n = counts.count(id) ? counts.at(id) : 0;
    std::printf("  %-24s %10llu messages", c.topic.c_str(), static_cast<unsigned long long>(n));
    if (r.file.summary && r.file.summary->channel_message_counts.count(id) &&
        r.file.summary->channel_message_counts.at(id) != n) {
      std::printf("  (summary says %llu)", static_cast<unsigned long long>(
                                               r.file.summary->channel_message_counts.at(id)));
    }
    std::printf("\n");
  }
  constexpr double kNsPerS = 1e9;
  std::printf("  %zu messages, log time %.6f s .. %.6f s (%.3f s), %llu chunks, %zu attachments\n",
              r.file.messages.size(), static_cast<double>(first) / kNsPerS,
              static_cast<double>(last) / kNsPerS, static_cast<double>(last - first) / kNsPerS,
              static_cast<unsigned long long>(r.file.chunks), r.file.attachments.size());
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
  for (const auto& t : rec::kRigTopics) topics += (topics.empty() ? "" : ", ") + std::string(t.topic);
  auto* csv = app.add_subcommand("csv", "Export one topic as CSV");
  csv->add_option("FILE", file, "Recording")->required();
  csv->add_option("--topic", topic, "One of: " + topics + " (the ehs/ may be left out)")->required();
  csv->add_option("--out", out_file, "CSV file to write ('-' = standard output)")->required();

  auto* info = app.add_subcommand("info", "Run metadata, messages per topic, time range");
  info->add_option("FILE", file, "Recording")->required();

  auto* json_cmd = app.add_subcommand("json", "Every message of every topic as JSON lines");
  json_cmd->add_option("FILE", file, "Recording")->required();
  json_cmd->add_option("--out", out_file, "File to write ('-' = standard output)")->required();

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
  compare->add_option("--label", labels, "Legend entry per file (default: the run's label)");
  add_size(compare);

  CLI11_PARSE(app, argc, argv);

  try {
    if (metrics->parsed()) {
      const auto r = load(file);
      report::MetricsOptions options;
      options.settle_time_s = settle_time_s;
      const report::RecordingMetrics m = report::tracking_metrics(r, options);
      print_metrics(r, m, settle_time_s, json);
      if (!m.non_finite.empty()) {
        std::cerr << "ehs-report: error: " << r.path << ": " << m.non_finite
                  << " not finite: the recording holds NaN or infinite positions, references "
                     "or currents\n";
        return kExitFailure;
      }
    } else if (timing->parsed()) {
      report::print_timing(std::cout, load(file));
    } else if (events->parsed()) {
      const auto r = load(file);
      report::print_events(std::cout, r, report::events(r));
    } else if (csv->parsed()) {
      const auto r = load(file);
      try {
        (void)report::channel_named(r, topic);
      } catch (const std::invalid_argument& e) {
        std::cerr << "ehs-report: " << e.what() << "\n";
        return kExitUsage;
      }
      std::size_t rows = 0;
      if (out_file == "-") {
        rows = report::write_csv(r, topic, std::cout);
      } else {
        ehs::write_file(out_file, [&](std::ostream& out) { rows = report::write_csv(r, topic, out); });
      }
      std::cerr << "ehs-report: " << rows << " '" << topic << "' messages written\n";
    } else if (info->parsed()) {
      print_info(load(file));
    } else if (json_cmd->parsed()) {
      const auto r = load(file);
      std::size_t n = 0;
      if (out_file == "-") {
        n = report::write_json_lines(r, std::cout);
      } else {
        ehs::write_file(out_file, [&](std::ostream& out) { n = report::write_json_lines(r, out); });
      }
      std::cerr << "ehs-report: " << n << " messages written\n";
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
