#include "bench/services/proc_stats.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace ehs::bench {
namespace {

// The value of "Key:\t123 kB"-style lines of a /proc status file.
std::uint64_t status_field(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::stoull(line.substr(key.size()));
  }
  return 0;
}

}  // namespace

ProcStats read_proc(pid_t pid) {
  ProcStats p;
  const std::string dir = "/proc/" + std::to_string(pid);
  p.peak_rss_kb = static_cast<long>(status_field(dir + "/status", "VmHWM:"));
  std::ifstream stat(dir + "/stat");
  const std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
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
  std::error_code gone;
  for (const auto& task : std::filesystem::directory_iterator(dir + "/task", gone)) {
    const std::string status = task.path().string() + "/status";
    const auto tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    p.thread_switches[tid] = status_field(status, "voluntary_ctxt_switches:") +
                             status_field(status, "nonvoluntary_ctxt_switches:");
  }
  return p;
}

std::uint64_t ProcStats::context_switches() const {
  std::uint64_t n = 0;
  for (const auto& [tid, switches] : thread_switches) n += switches;
  return n;
}

void ProcStats::merge(const ProcStats& newer) {
  peak_rss_kb = newer.peak_rss_kb;
  cpu_s = newer.cpu_s;
  for (const auto& [tid, switches] : newer.thread_switches) thread_switches[tid] = switches;
}

double steal_seconds() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  long long v[8] = {};
  stat >> cpu;
  for (long long& x : v) stat >> x;
  if (cpu != "cpu") return 0;
  return static_cast<double>(v[7]) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace ehs::bench
