// Benchmark harness of the distributed rig (prints figures; results and the
// commands in docs/benchmarks.md). Runs `ehs-rig run`, or the middleware's
// floor under it (floor_ring.cpp: the same four processes, topics, QoS and
// transport with no work in them), and watches the four processes from /proc:
//   lockstep:  plant steps per second through all four processes
//   real time: loop latency (sensor sample published -> its command received
//              by the plant) percentiles, too-late and lost counts
//   both:      peak RSS (VmHWM), CPU time and context switches per service,
//              context switches per step, and the host's steal time over the
//              run (a shared VM's figures depend on it)
// --vs-floor N runs N pairs, rig then floor, alternated in one sitting, and
// prints each pair and the medians with the ratio rig / floor. --secure P
// --vs-insecure N does the same for the secure rig against the insecure one,
// with each rig's discovery time (ehs-rig start to all four services active).
// --secure P with --vs-floor N (or --floor) runs the floor under the same
// DDS-Security as the rig (a throw-away keystore with the rig's identities,
// protection P), so the secure rig is compared with secure Fast DDS itself.
//
//   rig_bench [--mode lockstep|realtime] [--seconds S] [--scenario FILE] [--domain N]
//             [--rig FILE] [--secure none|sign|encrypt]
//             [--floor | --vs-floor N | --vs-insecure N] [--keep DIR]

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <google/protobuf/text_format.h>

#include "bench/services/proc_stats.h"
#include "config/config_loader.h"
#include "services/app/exit_codes.h"
#include "services/app/rig_config.h"
#include "services/launcher/child_process.h"
#include "services/launcher/secure_rig.h"

namespace {

using ehs::bench::ProcStats;
using ehs::services::ChildProcess;

constexpr const char* kServices[] = {"ehs-plant", "ehs-filter", "ehs-controller", "ehs-supervisor"};
constexpr const char* kFloorRoles[] = {"plant", "filter", "controller", "supervisor"};
// How often the watcher reads /proc while a run goes on.
constexpr std::chrono::milliseconds kWatchPeriod{20};
// A floor process still running this long after the scenario's own length
// stops by itself (--duration): the run failed.
constexpr double kFloorGraceS = 30;

struct Bench {
  std::string mode, rig_file, dir;
  std::string floor_rig_file;  // the floor's: rig_file, or it under --secure
  std::string secure;  // "": insecure; none, sign, encrypt: ehs-rig --secure --protection
  double seconds = 0;
  int domain = 0;
};

// One run's figures, rig or floor, read from the plant's log lines (the
// same lines for both) and from /proc.
struct RunFigures {
  bool ok = false;
  std::string failure;
  std::string rate_line, timing_line;
  double steps_per_s = 0, loop_s = 0;
  unsigned long long stepped = 0, received = 0, too_late = 0, lost = 0;
  double p50_us = 0, p99_us = 0;
  double active_s = 0;  // the rig's discovery and start-up (0: a floor run)
  std::map<std::string, ProcStats> services;
  double steal_pct = 0;

  double context_switches_per_step() const {
    unsigned long long n = 0;
    for (const auto& [svc, p] : services) n += p.context_switches();
    return stepped > 0 ? static_cast<double>(n) / static_cast<double>(stepped) : 0.0;
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string line_with(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  if (at == std::string::npos) return "";
  const auto start = text.rfind('\n', at);
  const auto begin = start == std::string::npos ? 0 : start + 1;
  return text.substr(begin, text.find('\n', at) - begin);
}

// The number right after `key` in `line` ("age p50 " -> 123.4), 0 if absent.
double number_after(const std::string& line, const std::string& key) {
  const auto at = line.find(key);
  return at == std::string::npos ? 0.0 : std::stod(line.substr(at + key.size()));
}
// The number right before `key` ("12 too late" -> 12), 0 if absent.
unsigned long long count_before(const std::string& line, const std::string& key) {
  const auto at = line.find(key);
  if (at == std::string::npos || at == 0) return 0;
  const auto start = line.rfind(' ', at - 1);
  return std::stoull(line.substr(start == std::string::npos ? 0 : start + 1));
}

void read_plant_log(const std::string& plant_log, RunFigures& f) {
  const std::string text = read_text(plant_log);
  f.rate_line = line_with(text, "stepped ");
  f.timing_line = line_with(text, "@ ehs-plant:");
  f.stepped = static_cast<unsigned long long>(number_after(f.rate_line, "stepped "));
  f.loop_s = number_after(f.rate_line, " samples in ");
  f.steps_per_s = f.loop_s > 0 ? static_cast<double>(f.stepped) / f.loop_s : 0.0;
  f.received = count_before(f.timing_line, " received");
  f.too_late = count_before(f.timing_line, " too late");
  f.lost = count_before(f.timing_line, " lost");
  f.p50_us = number_after(f.timing_line, "age p50 ");
  f.p99_us = number_after(f.timing_line, ", p99 ");
}

// Reads /proc every kWatchPeriod until `running` says the run is over; the
// last reading of each process is its figure.
std::map<std::string, ProcStats> watch(const std::function<bool()>& running,
                                       const std::function<std::map<std::string, pid_t>()>& pids) {
  std::map<std::string, ProcStats> last;
  std::map<std::string, pid_t> seen;
  while (running()) {
    for (const auto& [svc, pid] : pids()) {
      if (seen[svc] != pid) last[svc] = ProcStats{};  // started again: the new process only
      seen[svc] = pid;
      const ProcStats p = ehs::bench::read_proc(pid);
      if (p.peak_rss_kb > 0) last[svc].merge(p);  // the last reading before it exits
    }
    std::this_thread::sleep_for(kWatchPeriod);
  }
  return last;
}

double steal_percent(double steal_s, std::chrono::steady_clock::time_point start) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpus = static_cast<double>(sysconf(_SC_NPROCESSORS_ONLN));
  return wall > 0 ? 100.0 * steal_s / (wall * cpus) : 0.0;
}

RunFigures run_rig(const Bench& b, const std::string& dir) {
  RunFigures f;
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/rig.log";
  const double steal0 = ehs::bench::steal_seconds();
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> argv = {std::string(EHS_RIG_BIN), "run", b.dir + "/scenario.pbtxt",
                                   "--rig", b.rig_file, "--domain", std::to_string(b.domain),
                                   "--keep", dir + "/run"};
  if (!b.secure.empty()) argv.insert(argv.end(), {"--secure", "--protection", b.secure});
  ChildProcess rig("ehs-rig", argv, log);
  f.services = watch([&rig] { return rig.running(); },
                     [&log] {
                       std::map<std::string, pid_t> pids;
                       const std::string out = read_text(log);
                       for (const char* svc : kServices) {
                         const std::string key = std::string("started ") + svc + " (pid ";
                         // The last start: ehs-rig starts the services again after a
                         // stalled secure handshake (security.start_attempts).
                         const auto at = out.rfind(key);
                         if (at != std::string::npos) pids[svc] = std::stoi(out.substr(at + key.size()));
                       }
                       return pids;
                     });
  f.steal_pct = steal_percent(ehs::bench::steal_seconds() - steal0, start);
  if (!rig.exited_ok()) {
    f.failure = "ehs-rig " + rig.describe() + ":\n" + read_text(log);
    return f;
  }
  read_plant_log(dir + "/run/ehs-plant.log", f);
  f.active_s = number_after(line_with(read_text(log), "all four services active after "),
                            "all four services active after ");
  f.ok = f.stepped > 0;
  if (!f.ok) f.failure = "no 'stepped' line in " + dir + "/run/ehs-plant.log";
  return f;
}

// One start of the floor; *stalled: a ring process exited because its
// DDS-Security handshake never finished (the rest are stopped then).
RunFigures run_floor_once(const Bench& b, const std::string& dir, bool* stalled) {
  RunFigures f;
  std::filesystem::create_directories(dir);
  const double steal0 = ehs::bench::steal_seconds();
  const auto start = std::chrono::steady_clock::now();
  const double limit_s = b.seconds + kFloorGraceS;
  std::vector<std::unique_ptr<ChildProcess>> ring;
  for (int i = 3; i >= 0; --i) {  // plant last, as ehs-rig starts it
    ring.push_back(std::make_unique<ChildProcess>(
        kServices[i],
        std::vector<std::string>{std::string(EHS_FLOOR_BIN), kFloorRoles[i], "--scenario",
                                 b.dir + "/scenario.pbtxt", "--rig", b.floor_rig_file, "--domain",
                                 std::to_string(b.domain), "--duration", std::to_string(limit_s)},
        dir + "/" + kServices[i] + ".log"));
  }
  auto handshake_stalled = [&ring] {
    return std::any_of(ring.begin(), ring.end(), [](const auto& p) {
      return !p->running() && WIFEXITED(p->status()) &&
             WEXITSTATUS(p->status()) == ehs::services::kExitHandshakeStalled;
    });
  };
  f.services = watch(
      [&ring, &handshake_stalled] {
        return !handshake_stalled() &&
               std::any_of(ring.begin(), ring.end(), [](const auto& p) { return p->running(); });
      },
      [&ring] {
        std::map<std::string, pid_t> pids;
        for (const auto& p : ring) pids[p->name()] = p->pid();
        return pids;
      });
  f.steal_pct = steal_percent(ehs::bench::steal_seconds() - steal0, start);
  *stalled = handshake_stalled();
  for (const auto& p : ring) p->stop(std::chrono::milliseconds(1000));
  for (const auto& p : ring) {
    if (!p->exited_ok()) {
      f.failure += "floor " + p->name() + " " + p->describe() + ":\n" +
                   read_text(dir + "/" + p->name() + ".log");
    }
  }
  read_plant_log(dir + "/ehs-plant.log", f);
  f.ok = f.failure.empty() && f.stepped > 0;
  if (f.failure.empty() && !f.ok) f.failure = "no 'stepped' line in " + dir + "/ehs-plant.log";
  return f;
}

// The floor, started again after a stalled DDS-Security handshake as
// ehs-rig starts the rig again: up to the rig file's security.start_attempts.
RunFigures run_floor(const Bench& b, const std::string& dir) {
  const std::uint32_t attempts =
      ehs::services::load_rig_config(b.floor_rig_file).security().start_attempts();
  for (std::uint32_t attempt = 1;; ++attempt) {
    bool stalled = false;
    const std::string run_dir = attempt == 1 ? dir : dir + "-attempt" + std::to_string(attempt);
    RunFigures f = run_floor_once(b, run_dir, &stalled);
    if (!stalled || attempt >= attempts) return f;
    std::printf("  the floor's DDS-Security handshake stalled (Fast DDS 2.9.1, docs/security.md "
                "\"Known limits\"); starting it again (attempt %u of %u)\n",
                attempt + 1, attempts);
  }
}

// The floor under the rig's DDS-Security: a throw-away keystore in
// b.dir/keystore made by ehs-pki (beside ehs-rig) with the identities of
// ehs-rig's processes, and a copy of the rig file with security on at the
// protection of --secure. Returns the copy's path.
std::string secure_floor_rig(const Bench& b) {
  const std::string keystore = b.dir + "/keystore";
  ehs::services::make_throwaway_keystore(
      std::filesystem::path(EHS_RIG_BIN).parent_path().string(), keystore);
  ehs::config::RigConfig rig = ehs::services::load_rig_config(b.rig_file);
  ehs::config::RigSecurity& s = *rig.mutable_security();
  s.set_enabled(true);
  s.set_keystore(keystore);
  ehs::config::RigSecurity::Protection p = ehs::config::RigSecurity::ENCRYPT;
  std::string upper = b.secure;
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  ehs::config::RigSecurity::Protection_Parse(upper, &p);
  s.set_protection(p);
  std::string text;
  google::protobuf::TextFormat::PrintToString(rig, &text);
  const std::string path = b.dir + "/floor_rig.pbtxt";
  std::ofstream(path) << text;
  return path;
}

void print_run(const char* what, const RunFigures& f) {
  std::printf("%s:\n  %s\n  %s\n", what, f.rate_line.c_str(), f.timing_line.c_str());
  if (f.active_s > 0) std::printf("  all four services active %.2f s after ehs-rig started\n", f.active_s);
  std::printf("  %-15s %12s %12s %14s %14s\n", "service", "peak RSS MB", "CPU s", "CPU % of wall",
              "ctx switches");
  for (const auto& [svc, p] : f.services) {
    std::printf("  %-15s %12.1f %12.2f %14.1f %14llu\n", svc.c_str(),
                static_cast<double>(p.peak_rss_kb) / 1024.0, p.cpu_s,
                f.loop_s > 0 ? 100.0 * p.cpu_s / f.loop_s : 0.0,
                static_cast<unsigned long long>(p.context_switches()));
  }
  std::printf("  context switches per step (4 processes): %.1f\n", f.context_switches_per_step());
  std::printf("  host steal time during the run: %.2f %%\n", f.steal_pct);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

double late_percent(const RunFigures& f) {
  return f.received + f.lost > 0
             ? 100.0 * static_cast<double>(f.too_late + f.lost) / static_cast<double>(f.received + f.lost)
             : 0.0;
}

// The pair table of runs a against runs b (rig / floor, secure / insecure):
// lockstep compares steps/s, real time the loop latency.
void print_pairs(const Bench& bench, const char* a, const char* b,
                 const std::vector<std::pair<RunFigures, RunFigures>>& pairs) {
  const bool lockstep = bench.mode != "realtime";
  std::printf("\n%s vs %s, %zu alternated pairs (%s, %s, %g s each):\n", a, b, pairs.size(),
              bench.mode.c_str(), bench.rig_file.c_str(), bench.seconds);
  auto head = [](const char* who, const char* what) { return std::string(who) + " " + what; };
  if (lockstep) {
    std::printf("  %4s %12s %12s %10s %12s %12s %8s %8s %9s %9s\n", "pair", head(a, "step/s").c_str(),
                head(b, "step/s").c_str(), (std::string(a) + "/" + b).c_str(), head(a, "cs/st").c_str(), head(b, "cs/st").c_str(),
                "steal a", "steal b", head(a, "disc s").c_str(), head(b, "disc s").c_str());
  } else {
    std::printf("  %4s %9s %9s %7s %9s %9s %7s %8s %8s %8s %8s\n", "pair", head(a, "p50").c_str(),
                head(b, "p50").c_str(), "ratio", head(a, "p99").c_str(), head(b, "p99").c_str(),
                "ratio", head(a, "lt%").c_str(), head(b, "lt%").c_str(), head(a, "cs").c_str(),
                head(b, "cs").c_str());
  }
  std::vector<double> c[8];
  int n = 0;
  for (const auto& [r, f] : pairs) {
    ++n;
    if (lockstep) {
      std::printf("  %4d %12.0f %12.0f %10.3f %12.1f %12.1f %7.2f%% %7.2f%% %9.2f %9.2f\n", n,
                  r.steps_per_s, f.steps_per_s, ratio(r.steps_per_s, f.steps_per_s),
                  r.context_switches_per_step(), f.context_switches_per_step(), r.steal_pct,
                  f.steal_pct, r.active_s, f.active_s);
      c[0].push_back(r.steps_per_s);
      c[1].push_back(f.steps_per_s);
      c[2].push_back(ratio(r.steps_per_s, f.steps_per_s));
    } else {
      std::printf("  %4d %9.1f %9.1f %7.3f %9.1f %9.1f %7.3f %8.3f %8.3f %8.1f %8.1f\n", n, r.p50_us,
                  f.p50_us, ratio(r.p50_us, f.p50_us), r.p99_us, f.p99_us, ratio(r.p99_us, f.p99_us),
                  late_percent(r), late_percent(f), r.context_switches_per_step(),
                  f.context_switches_per_step());
      c[0].push_back(r.p50_us);
      c[1].push_back(f.p50_us);
      c[2].push_back(ratio(r.p50_us, f.p50_us));
      c[5].push_back(r.p99_us);
      c[6].push_back(f.p99_us);
      c[7].push_back(ratio(r.p99_us, f.p99_us));
    }
    c[3].push_back(r.context_switches_per_step());
    c[4].push_back(f.context_switches_per_step());
  }
  if (lockstep) {
    std::printf("  %4s %12.0f %12.0f %10.3f %12.1f %12.1f\n", "med", median(c[0]), median(c[1]),
                median(c[2]), median(c[3]), median(c[4]));
  } else {
    std::printf("  %4s %9.1f %9.1f %7.3f %9.1f %9.1f %7.3f %8s %8s %8.1f %8.1f\n", "med",
                median(c[0]), median(c[1]), median(c[2]), median(c[5]), median(c[6]), median(c[7]),
                "", "", median(c[3]), median(c[4]));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rig_bench: speed, latency, RSS and CPU of the distributed rig and of its floor"};
  Bench b;
  b.mode = "lockstep";
  b.seconds = 20;
  b.domain = 90;
  std::string scenario_name = "condition1_nominal.pbtxt", keep_dir;
  bool floor_only = false;
  int pairs = 0, secure_pairs = 0;
  app.add_option("--mode", b.mode, "lockstep or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--seconds", b.seconds, "Scenario duration, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--scenario", scenario_name, "Scenario file")->capture_default_str();
  app.add_option("--domain", b.domain, "DDS domain")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--rig", b.rig_file, "Rig config (default: rig/lockstep.pbtxt or rig/realtime.pbtxt)");
  app.add_option("--secure", b.secure,
                 "DDS-Security on (ehs-rig --secure, throw-away keystore) with this payload "
                 "protection; with --floor or --vs-floor the floor runs under the same security")
      ->check(CLI::IsMember({"none", "sign", "encrypt"}));
  auto* floor_flag = app.add_flag("--floor", floor_only,
                                  "Run the middleware's floor (floor_ring) instead of the rig");
  auto* vs_floor = app.add_option("--vs-floor", pairs, "Run N pairs, rig then floor, and print the ratios")
                       ->check(CLI::PositiveNumber)
                       ->excludes(floor_flag);
  app.add_option("--vs-insecure", secure_pairs,
                 "With --secure: run N pairs, secure rig then insecure rig, and print the ratios")
      ->check(CLI::PositiveNumber)
      ->excludes(floor_flag)
      ->excludes(vs_floor);
  app.add_option("--keep", keep_dir,
                 "Keep the run's files (service logs, traces, rig log) in this new directory");
  CLI11_PARSE(app, argc, argv);
  if (!keep_dir.empty() && std::filesystem::exists(keep_dir)) {
    std::fprintf(stderr, "rig_bench: --keep %s: already exists (it would be overwritten)\n",
                 keep_dir.c_str());
    return 2;
  }
  if (secure_pairs > 0 && b.secure.empty()) {
    std::fprintf(stderr, "rig_bench: --vs-insecure needs --secure none|sign|encrypt\n");
    return 2;
  }
  if (b.rig_file.empty()) b.rig_file = b.mode == "realtime" ? "rig/realtime.pbtxt" : "rig/lockstep.pbtxt";
  try {
    const ehs::config::RigConfig rig = ehs::services::load_rig_config(b.rig_file);
    const bool realtime = rig.clock() == ehs::config::RigConfig::REAL_TIME;
    if (realtime != (b.mode == "realtime")) {
      std::fprintf(stderr, "rig_bench: --rig %s: its clock is %s, not --mode %s\n",
                   b.rig_file.c_str(), realtime ? "REAL_TIME" : "LOCKSTEP", b.mode.c_str());
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rig_bench: %s\n", e.what());
    return 2;
  }

  char dir_pattern[] = "/tmp/rig-bench-XXXXXX";
  b.dir = mkdtemp(dir_pattern);
  ehs::config::Scenario scenario = ehs::config::load_scenario(scenario_name);
  scenario.set_duration_s(b.seconds);
  std::string text;
  google::protobuf::TextFormat::PrintToString(scenario, &text);
  std::ofstream(b.dir + "/scenario.pbtxt") << text;

  std::printf("rig_bench --mode %s --seconds %g --rig %s\n", b.mode.c_str(), b.seconds,
              b.rig_file.c_str());
  b.floor_rig_file = b.rig_file;
  if (!b.secure.empty() && (pairs > 0 || floor_only)) {
    try {
      b.floor_rig_file = secure_floor_rig(b);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rig_bench: the secure floor's keystore: %s\n", e.what());
      std::filesystem::remove_all(b.dir);
      return 1;
    }
    std::printf("rig and floor under DDS-Security, protection %s (the floor's keystore: a "
                "throw-away one, removed at the end)\n", b.secure.c_str());
  }
  int status = 0;
  auto check = [&status](const RunFigures& f) {
    if (!f.ok) {
      std::printf("run failed: %s\n", f.failure.c_str());
      status = 1;
    }
    return f.ok;
  };
  if (pairs > 0) {
    std::vector<std::pair<RunFigures, RunFigures>> results;
    for (int i = 1; i <= pairs && status == 0; ++i) {
      const std::string n = std::to_string(i);
      RunFigures r = run_rig(b, b.dir + "/rig-" + n);
      if (check(r)) print_run(("rig, pair " + n).c_str(), r);
      RunFigures f = run_floor(b, b.dir + "/floor-" + n);
      if (check(f)) print_run(("floor, pair " + n).c_str(), f);
      if (status == 0) results.emplace_back(std::move(r), std::move(f));
    }
    if (!results.empty()) print_pairs(b, "rig", "floor", results);
  } else if (secure_pairs > 0) {
    Bench insecure = b;
    insecure.secure.clear();
    std::vector<std::pair<RunFigures, RunFigures>> results;
    for (int i = 1; i <= secure_pairs && status == 0; ++i) {
      const std::string n = std::to_string(i);
      RunFigures s = run_rig(b, b.dir + "/secure-" + n);
      if (check(s)) print_run(("secure rig (" + b.secure + "), pair " + n).c_str(), s);
      RunFigures r = run_rig(insecure, b.dir + "/insecure-" + n);
      if (check(r)) print_run(("insecure rig, pair " + n).c_str(), r);
      if (status == 0) results.emplace_back(std::move(s), std::move(r));
    }
    if (!results.empty()) print_pairs(b, "sec", "insec", results);
  } else {
    const RunFigures f = floor_only ? run_floor(b, b.dir + "/floor") : run_rig(b, b.dir + "/rig");
    if (check(f)) print_run(floor_only ? "floor" : "rig", f);
  }

  std::filesystem::remove_all(b.dir + "/keystore");  // private keys: never kept
  if (keep_dir.empty() && status == 0) {
    std::filesystem::remove_all(b.dir);
  } else {
    if (keep_dir.empty()) keep_dir = b.dir;
    std::error_code same_filesystem;
    if (keep_dir != b.dir) std::filesystem::rename(b.dir, keep_dir, same_filesystem);
    if (same_filesystem) {  // another file system: copy, then remove
      std::filesystem::copy(b.dir, keep_dir, std::filesystem::copy_options::recursive);
      std::filesystem::remove_all(b.dir);
    }
    std::printf("run files kept in %s\n", keep_dir.c_str());
  }
  return status;
}
