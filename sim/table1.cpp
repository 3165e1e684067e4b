#include "sim/table1.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <ostream>
#include <thread>

#include "common/number_text.h"
#include "config/config_loader.h"
#include "sim/paper_table1.h"

namespace ehs::sim {

const std::vector<std::string>& table1_condition_files() {
  static const std::vector<std::string> files = {"condition1_nominal.pbtxt",
                                                 "condition2_sudden_load.pbtxt",
                                                 "condition3_variation_load.pbtxt"};
  return files;
}

std::vector<Table1Case> table1_cases(const std::string& gains_preset) {
  const std::string preset_file = config::gains_preset_file(gains_preset);
  std::vector<Table1Case> cases;
  for (const bool noisy : {false, true}) {
    int condition = 0;
    for (const auto& file : table1_condition_files()) {
      ++condition;
      config::Scenario base = config::load_scenario(file);
      config::apply_gains_preset(preset_file, &base);
      base.mutable_sensor()->set_noise_enabled(noisy);
      for (const char* law : {"pid", "drc", "narc"}) {
        cases.push_back({condition, law, noisy, base});
      }
    }
  }
  return cases;
}

std::vector<Table1Entry> run_table1(const std::vector<Table1Case>& cases, const Table1Runner& runner,
                                    unsigned threads) {
  std::vector<Table1Entry> entries(cases.size());
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(cases.size()));
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (std::size_t i = next++; i < cases.size(); i = next++) {
      if (failed) return;  // one case failed: the table is not made, start no other
      try {
        const Table1Case& c = cases[i];
        entries[i] = {c.condition, c.scenario.name(), c.law, c.noisy, runner(c)};
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  return entries;
}

namespace {
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
}  // namespace

void print_table1(std::ostream& out, const std::vector<Table1Entry>& entries) {
  for (const bool noisy : {false, true}) {
    out << (noisy ? "\nWith the standard sensor noise (1 um, 1 mm/s, 50 kPa):\n"
                  : "Noise-free sensors:\n");
    out << "cond law  |  M (mm)   mu (mm)  phi (deg) | M>1s (mm) max|u| (mA) sat % |"
           " paper M / mu / phi\n";
    out << "---- ---- + -------- --------- --------- + --------- ----------- ----- +"
           " ------------------\n";
    for (const auto& e : entries) {
      if (e.noisy != noisy) continue;
      const auto& m = e.metrics;
      std::string paper = "-";
      if (const PaperMetrics* p = paper_metrics(e.law, e.condition)) {
        paper = short_number(p->max_error_mm) + " / " + short_number(p->mean_error_mm) + " / " +
                short_number(p->phase_lag_deg);
      }
      char line[256];
      std::snprintf(line, sizeof line,
                    "%4d %-4s | %8.4f %9.5f %9.5f | %9.4f %11.3f %5.1f | %s\n", e.condition,
                    e.law.c_str(), m.max_error_mm, m.mean_error_mm, m.phase_lag_deg,
                    m.max_error_after_settle_mm, m.max_abs_u_ma, m.saturated_percent,
                    paper.c_str());
      out << line;
    }
  }
}

void print_table1_json(std::ostream& out, const std::vector<Table1Entry>& entries) {
  const auto num = [](double v) { return std::isfinite(v) ? exact_number(v) : std::string("null"); };
  out << "[\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const auto& m = e.metrics;
    out << "  {\"condition\": " << e.condition << ", \"scenario\": \"" << e.condition_name
        << "\", \"law\": \"" << e.law << "\", \"noise\": " << (e.noisy ? "true" : "false")
        << ", \"M_mm\": " << num(m.max_error_mm) << ", \"mu_mm\": " << num(m.mean_error_mm)
        << ", \"phi_deg\": " << num(m.phase_lag_deg)
        << ", \"M_after_settle_mm\": " << num(m.max_error_after_settle_mm)
        << ", \"max_abs_u_ma\": " << num(m.max_abs_u_ma)
        << ", \"saturated_percent\": " << num(m.saturated_percent);
    if (const PaperMetrics* p = paper_metrics(e.law, e.condition)) {
      out << ", \"paper\": {\"M_mm\": " << num(p->max_error_mm)
          << ", \"mu_mm\": " << num(p->mean_error_mm) << ", \"phi_deg\": " << num(p->phase_lag_deg)
          << "}";
    }
    out << "}" << (i + 1 < entries.size() ? "," : "") << "\n";
  }
  out << "]\n";
}

}  // namespace ehs::sim
