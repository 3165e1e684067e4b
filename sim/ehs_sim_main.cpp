// ehs-sim: the in-process simulator. Fast, deterministic, for design work,
// sweeps and tests (docs/architecture.md, "one idea", way 1).
//
//   ehs-sim table1 [--gains PRESET] [--json] [--threads N] [--record-dir DIR] [--duration S]
//   ehs-sim run --scenario FILE --controller NAME [--gains PRESET] [--noise] --out trace.csv
//              [--record FILE]
//   ehs-sim open-loop --input u.csv [--scenario FILE] --out trace.csv

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/output_file.h"
#include "config/config_loader.h"
#include "config/current_limit.h"
#include "controller/control_law_factory.h"
#include "plant_sim/open_loop.h"
#include "recording/report/table1_figures.h"
#include "recording/run_writer.h"
#include "recording/sim_recorder.h"
#include "run/tracking_metrics.h"
#include "sim/closed_loop.h"
#include "sim/table1.h"
#include "sim/trace_writer.h"

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitFailure = 1;

ehs::recording::SimRunInfo run_info(const std::string& gains) {
  ehs::recording::SimRunInfo info;
  info.software_version = EHS_VERSION;
  info.start_time_unix_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count();
  info.gains_preset = gains;
  return info;
}

// A recorder for one run, closed (and its errors raised) by finish().
class RunRecording {
 public:
  RunRecording(const std::string& path, const ehs::config::Scenario& scenario,
               const std::string& law, const ehs::recording::SimRunInfo& info)
      : writer_(path, ehs::recording::sim_run_info(scenario, law, info),
                ehs::recording::parameter_set(scenario, law),
                ehs::recording::scenario_files(scenario)),
        recorder_(writer_, scenario, law) {}
  ehs::run::SampleCallback callback() { return recorder_.callback(); }
  void finish() { writer_.close(); }

 private:
  ehs::recording::RunWriter writer_;
  ehs::recording::SimRecorder recorder_;
};

// Throws ConfigError naming `where` and the known laws.
void require_law(const std::string& law, const std::string& where) {
  try {
    ehs::control::parse_law(law);
  } catch (const std::invalid_argument& e) {
    throw ehs::config::ConfigError(where, 0, "", e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ehs-sim: in-process simulation of the electro-hydraulic servo axis"};
  app.require_subcommand(1);

  std::string gains = "stable";
  bool json = false;
  unsigned threads = 0;
  auto* table1 = app.add_subcommand("table1", "Reproduce the paper's Table 1 (3 laws x 3 conditions, "
                                              "noise-free and with sensor noise)");
  table1->add_option("--gains", gains, "Gains preset (stable, paper) or a ControllerConfig file")
      ->capture_default_str();
  table1->add_flag("--json", json, "Print JSON instead of the table");
  table1->add_option("--threads", threads, "Worker threads (0 = one per core)")->capture_default_str();
  double case_duration_s = 0;
  table1->add_option("--duration", case_duration_s,
                     "Run every case for this many plant seconds instead of its own (as ehs-rig "
                     "table1 --duration)")
      ->check(CLI::PositiveNumber);
  std::string record_dir;
  table1->add_option("--record-dir", record_dir,
                     "Write each case's recording and the figures (PNG) into this directory");

  std::string scenario_file = "condition1_nominal.pbtxt";
  std::string law = ehs::control::default_law_name();
  std::string out_file;
  bool noise = false;
  auto* run = app.add_subcommand("run", "Run one scenario and write its per-sample trace");
  run->add_option("--scenario", scenario_file, "Scenario file (a path, or a name in configs/)")
      ->capture_default_str();
  run->add_option("--controller", law, "Control law: " + ehs::control::known_law_names())
      ->capture_default_str();
  run->add_option("--gains", gains, "Gains preset (stable, paper) or a ControllerConfig file")
      ->capture_default_str();
  run->add_flag("--noise", noise, "Switch the standard sensor noise on");
  std::vector<std::string> overrides;
  run->add_option("--override", overrides,
                  "Scenario fields in text format merged on top, e.g. "
                  "'controller { narc { eta3: 4.6e-3 } }' (repeatable, applied in order). "
                  "A repeated field given here replaces the scenario's list: "
                  "'load { step { time_s: 5 } }' leaves that one step");
  run->add_option("--out", out_file, "Trace CSV to write")->required();
  std::string record_file;
  run->add_option("--record", record_file, "Also write a recording (for ehs-report)");

  std::string input_file;
  auto* open_loop = app.add_subcommand("open-loop", "Drive the plant with a valve-current CSV (t, u)");
  open_loop->add_option("--input", input_file,
                        "CSV with a header naming columns t (s) and u (mA), any order, others "
                        "ignored; times on the sample grid")
      ->required();
  open_loop->add_option("--scenario", scenario_file, "Scenario for the plant and sample time")
      ->capture_default_str();
  open_loop->add_option("--out", out_file, "Trace CSV to write")->required();

  CLI11_PARSE(app, argc, argv);

  try {
    if (table1->parsed()) {
      auto cases = ehs::sim::table1_cases(gains);
      if (case_duration_s > 0) {
        for (auto& c : cases) c.scenario.set_duration_s(case_duration_s);
      }
      std::vector<std::string> files;
      if (!record_dir.empty()) {
        std::filesystem::create_directories(record_dir);
        files = ehs::recording::report::table1_recording_files(cases, record_dir);
      }
      const auto info = run_info(gains);
      const auto entries = ehs::sim::run_table1(
          cases,
          [&](const ehs::run::Table1Case& c) {
            if (record_dir.empty()) return ehs::sim::run_closed_loop(c.scenario, c.law).metrics;
            const std::size_t i = static_cast<std::size_t>(&c - cases.data());
            RunRecording rec(files[i], c.scenario, c.law, info);
            ehs::sim::RunOptions options;
            options.on_sample = rec.callback();
            const auto metrics = ehs::sim::run_closed_loop(c.scenario, c.law, options).metrics;
            rec.finish();
            return metrics;
          },
          threads);
      if (!record_dir.empty()) {
        ehs::recording::report::write_table1_figures(cases, files, record_dir);
      }
      if (json) {
        ehs::sim::print_table1_json(std::cout, entries);
      } else {
        ehs::sim::print_table1(std::cout, entries);
      }
      return 0;
    }
    if (run->parsed()) {
      require_law(law, "--controller");
      auto scenario = ehs::config::load_scenario(scenario_file);
      ehs::config::apply_gains_preset(ehs::config::gains_preset_file(gains), &scenario);
      if (noise) scenario.mutable_sensor()->set_noise_enabled(true);
      for (std::size_t i = 0; i < overrides.size(); ++i) {
        ehs::config::apply_override(overrides[i], "--override #" + std::to_string(i + 1),
                                    &scenario);
      }
      ehs::sim::RunResult result;
      ehs::write_file(out_file, [&](std::ostream& out) {
        ehs::sim::TraceWriter writer(out);
        std::unique_ptr<RunRecording> rec;
        ehs::run::SampleCallback record;
        if (!record_file.empty()) {
          rec = std::make_unique<RunRecording>(record_file, scenario, law, run_info(gains));
          record = rec->callback();
        }
        ehs::sim::RunOptions options;
        options.on_sample = [&writer, &record](const ehs::run::LoopSample& s) {
          writer.write(s);
          if (record) record(s);
        };
        result = ehs::sim::run_closed_loop(scenario, law, options);
        if (rec) rec->finish();
      });
      std::printf("%s\n", ehs::run::metrics_line(result.scenario, result.law, result.metrics).c_str());
      return 0;
    }
    if (open_loop->parsed()) {
      const auto scenario = ehs::config::load_scenario(scenario_file);
      // The input is read and checked before the output file exists.
      const ehs::plant::ValveSequence u = ehs::plant::read_valve_csv(
          input_file, ehs::config::hard_current_limit_ma(scenario), scenario.sample_time_s());
      for (const std::string& w : u.warnings) std::cerr << "ehs-sim: warning: " << w << "\n";
      ehs::write_file(out_file,
                      [&](std::ostream& out) { ehs::plant::run_open_loop(scenario, u, out); });
      return 0;
    }
  } catch (const ehs::config::ConfigError& e) {
    std::cerr << "ehs-sim: configuration error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "ehs-sim: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "ehs-sim: " << e.what() << "\n";
    return kExitFailure;
  }
  return 0;
}
