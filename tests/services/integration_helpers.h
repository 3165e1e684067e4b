#pragma once
// Helpers of the multi-process tests: run the real executables (paths from
// CMake), capture what they print, make per-test scenario and rig files.
// Every test uses its own DDS domain so ctest can run them in parallel.

#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "services/launcher/child_process.h"

namespace ehs::services::testing_support {

inline std::string bin(const char* name) { return std::string(EHS_RIG_BIN_DIR) + "/" + name; }
inline std::string sim_bin() { return EHS_SIM_BIN; }

// The argv of one service started by hand: its binary, the options every
// service of the rig shares, then its own.
inline std::vector<std::string> service_argv(const char* service,
                                             const std::vector<std::string>& common,
                                             const std::vector<std::string>& extra) {
  std::vector<std::string> a = {bin(service)};
  a.insert(a.end(), common.begin(), common.end());
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

inline std::string make_temp_dir() {
  std::string pattern = ::testing::TempDir() + "ehs-rig-test-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp " << pattern;
  return pattern;
}

// A temporary directory, removed at the end of a test that passed (kept for
// a look after a failure).
struct ScopedDir {
  ScopedDir() : path(make_temp_dir()) {}
  ~ScopedDir() {
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(path);
  }
  ScopedDir(const ScopedDir&) = delete;
  ScopedDir& operator=(const ScopedDir&) = delete;
  std::string path;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

struct Output {
  int exit_code = -1;  // -1: killed by a signal or timed out
  std::string text;    // stdout and stderr together
};

// Runs a program to its end (or kills it after timeout_s) and returns what it printed.
inline Output run(const std::vector<std::string>& argv, const std::string& log,
                  double timeout_s = 120) {
  ChildProcess p(argv.front(), argv, log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!p.poll() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Output out;
  if (!p.poll()) {
    p.stop(std::chrono::milliseconds(1000));
    ADD_FAILURE() << argv.front() << " did not finish within " << timeout_s << " s";
  } else if (WIFEXITED(p.status())) {
    out.exit_code = WEXITSTATUS(p.status());
  }
  out.text = read_text(log);
  return out;
}

// A shipped scenario with another duration (and noise), as a file in dir.
// Writes `s` as DIR/scenario.pbtxt; returns its path.
inline std::string write_scenario(const std::string& dir, const config::Scenario& s) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(s, &text);
  const std::string path = dir + "/scenario.pbtxt";
  write_text(path, text);
  return path;
}

inline std::string scenario_file(const std::string& dir, const char* shipped, double duration_s,
                                 bool noisy = false) {
  config::Scenario s = config::load_scenario(shipped);
  s.set_duration_s(duration_s);
  if (noisy) s.mutable_sensor()->set_noise_enabled(true);
  return write_scenario(dir, s);
}

// A real-time run on a loaded host: requests that miss their period must not
// fault it (the miss policy's own tests judge that), so misses never escalate.
inline void never_escalate_misses(config::Scenario& s) {
  s.mutable_supervisor()->mutable_miss_policy()->set_tolerated_misses(1'000'000);
  s.mutable_supervisor()->mutable_miss_policy()->set_escalate_after_misses(1'000'001);
}

// The supervisor's loop watchdog: "plant lost" / "filter lost" after `periods`.
inline void set_lost_periods(config::Scenario& s, std::uint32_t periods) {
  s.mutable_supervisor()->mutable_loop_watchdog()->set_plant_lost_periods(periods);
  s.mutable_supervisor()->mutable_loop_watchdog()->set_filter_lost_periods(periods);
}

// The value after `key` in `text` ("exact: M=... mu=..."), as a string.
inline std::string field(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  if (at == std::string::npos) return "";
  const auto start = at + key.size();
  const auto end = text.find_first_of(" \n", start);
  return text.substr(start, end - start);
}

// The integer just before the first `suffix` in `text` ("..., 75 duplicate, ..."), or -1.
inline long count_before(const std::string& text, const std::string& suffix) {
  const auto at = text.find(suffix);
  if (at == std::string::npos) return -1;
  auto start = at;
  while (start > 0 && std::isdigit(static_cast<unsigned char>(text[start - 1]))) --start;
  if (start == at) return -1;
  return std::stol(text.substr(start, at - start));
}

// UDP datagrams this network namespace has received (/proc/net/snmp, Udp
// InDatagrams): what went over UDP rather than shared memory during a run
// (the integration tests run one at a time).
inline unsigned long long udp_datagrams_received() {
  std::istringstream snmp(read_text("/proc/net/snmp"));
  std::string header, values;
  while (std::getline(snmp, header) && std::getline(snmp, values)) {
    if (header.rfind("Udp:", 0) != 0) continue;
    std::istringstream h(header), v(values);
    for (std::string name, value; h >> name && v >> value;) {
      if (name == "InDatagrams") return std::stoull(value);
    }
  }
  return 0;
}

}  // namespace ehs::services::testing_support
