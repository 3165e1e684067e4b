// Benchmark harness of the distributed rig (prints figures; results and the
// commands in docs/benchmarks.md). Runs `ehs-rig run` and watches its four
// services from /proc:
//   lockstep:  plant steps per second through all four processes
//   real time: loop latency (sensor sample published -> its command received
//              by the plant) percentiles, too-late and lost counts
//   both:      peak RSS (VmHWM) and CPU time per service, and the host's
//              steal time over the run (a shared VM's figures depend on it)
//
//   rig_bench [--mode lockstep|realtime] [--seconds S] [--scenario FILE] [--domain N]
//             [--rig FILE] [--keep DIR]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <google/protobuf/text_format.h>

#include "config/config_loader.h"
#include "services/launcher/child_process.h"

namespace {

struct ProcStats {
  long peak_rss_kb = 0;
  double cpu_s = 0;
};

ProcStats read_proc(long pid) {
  ProcStats p;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) p.peak_rss_kb = std::stol(line.substr(6));
  }
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return p;
  std::istringstream rest(text.substr(close + 2));
  std::vector<std::string> f;
  std::string tok;
  while (rest >> tok) f.push_back(tok);
  // Fields after the name: state is f[0]; utime and stime are fields 14 and 15 of stat.
  if (f.size() > 12) {
    const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
    p.cpu_s = (std::stod(f[11]) + std::stod(f[12])) / ticks;
  }
  return p;
}

// Time this VM's CPUs were ready but the hypervisor ran something else
// (/proc/stat "steal", summed over CPUs), s. The rig's figures move with it:
// a loop thread not run for 10 ms is 10 too-late samples whatever its priority.
double steal_seconds() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  long long v[8] = {};
  stat >> cpu;
  for (long long& x : v) stat >> x;
  if (cpu != "cpu") return 0;
  return static_cast<double>(v[7]) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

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
  const auto end = text.find('\n', at);
  return text.substr(start == std::string::npos ? 0 : start + 1,
                     end - (start == std::string::npos ? 0 : start + 1));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rig_bench: speed, latency, RSS and CPU of the distributed rig"};
  std::string mode = "lockstep", scenario_name = "condition1_nominal.pbtxt", rig_file;
  double seconds = 20;
  int domain = 90;
  app.add_option("--mode", mode, "lockstep or realtime")->capture_default_str();
  app.add_option("--seconds", seconds, "Scenario duration, s")->capture_default_str();
  app.add_option("--scenario", scenario_name, "Scenario file")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain")->capture_default_str();
  app.add_option("--rig", rig_file, "Rig config (default: rig/lockstep.pbtxt or rig/realtime.pbtxt)");
  std::string keep_dir;
  app.add_option("--keep", keep_dir,
                 "Keep the run's files (service logs, traces, rig log) in this new directory");
  CLI11_PARSE(app, argc, argv);
  if (!keep_dir.empty() && std::filesystem::exists(keep_dir)) {
    std::fprintf(stderr, "rig_bench: --keep %s: already exists (it would be overwritten)\n",
                 keep_dir.c_str());
    return 2;
  }
  if (rig_file.empty()) rig_file = mode == "realtime" ? "rig/realtime.pbtxt" : "rig/lockstep.pbtxt";

  char dir_pattern[] = "/tmp/rig-bench-XXXXXX";
  const std::string dir = mkdtemp(dir_pattern);
  ehs::config::Scenario scenario = ehs::config::load_scenario(scenario_name);
  scenario.set_duration_s(seconds);
  std::string text;
  google::protobuf::TextFormat::PrintToString(scenario, &text);
  std::ofstream(dir + "/scenario.pbtxt") << text;

  const std::string log = dir + "/rig.log";
  const double steal_start_s = steal_seconds();
  const auto wall_start = std::chrono::steady_clock::now();
  ehs::services::ChildProcess rig(
      "ehs-rig",
      {std::string(EHS_RIG_BIN), "run", dir + "/scenario.pbtxt", "--rig", rig_file, "--domain",
       std::to_string(domain), "--keep", dir + "/run"},
      log);
  std::map<std::string, long> pids;
  std::map<std::string, ProcStats> last;
  while (rig.running()) {
    const std::string out = read_text(log);
    for (const char* svc : {"ehs-plant", "ehs-filter", "ehs-controller", "ehs-supervisor"}) {
      const std::string key = std::string("started ") + svc + " (pid ";
      const auto at = out.find(key);
      if (at != std::string::npos) pids[svc] = std::stol(out.substr(at + key.size()));
    }
    for (const auto& [svc, pid] : pids) {
      const ProcStats p = read_proc(pid);
      if (p.peak_rss_kb > 0) last[svc] = p;  // the last reading before it exits
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double steal_s = steal_seconds() - steal_start_s;
  const double run_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const std::string out = read_text(log);
  if (!rig.exited_ok()) {
    std::printf("ehs-rig %s:\n%s\nrun files left in %s\n", rig.describe().c_str(), out.c_str(),
                dir.c_str());
    return 1;
  }
  const std::string plant_log = read_text(dir + "/run/ehs-plant.log");
  std::printf("rig_bench --mode %s --seconds %g --rig %s\n", mode.c_str(), seconds,
              rig_file.c_str());
  std::printf("  %s\n", line_with(plant_log, "stepped").c_str());
  std::printf("  %s\n", line_with(out, "@ ehs-plant").c_str());
  std::printf("  %-15s %12s %12s %14s\n", "service", "peak RSS MB", "CPU s", "CPU % of wall");
  const std::string rate_line = line_with(plant_log, "stepped");
  double wall = seconds;
  const auto in_at = rate_line.find(" in ");
  if (in_at != std::string::npos) wall = std::stod(rate_line.substr(in_at + 4));
  for (const auto& [svc, p] : last) {
    std::printf("  %-15s %12.1f %12.2f %14.1f\n", svc.c_str(),
                static_cast<double>(p.peak_rss_kb) / 1024.0, p.cpu_s, 100.0 * p.cpu_s / wall);
  }
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  std::printf("  host steal time during the run: %.2f s of %.1f s x %ld CPUs (%.2f %%)\n", steal_s,
              run_wall_s, cpus, 100.0 * steal_s / (run_wall_s * static_cast<double>(cpus)));
  if (keep_dir.empty()) {
    std::filesystem::remove_all(dir);
  } else {
    std::error_code same_filesystem;
    std::filesystem::rename(dir, keep_dir, same_filesystem);
    if (same_filesystem) {  // another file system: copy, then remove
      std::filesystem::copy(dir, keep_dir, std::filesystem::copy_options::recursive);
      std::filesystem::remove_all(dir);
    }
    std::printf("  run files kept in %s\n", keep_dir.c_str());
  }
  return 0;
}
