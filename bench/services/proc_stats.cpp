#include "bench/services/proc_stats.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ehs::bench {
namespace {

// The value of "Key:\t123 kB"-style lines of a /proc status file.
std::uint64_t status_field(const std::string& path, const std::string& key) {
  std::istringstream in(proc_text(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::stoull(line.substr(key.size()));
  }
  return 0;
}

}  // namespace

// Not an ifstream: a read of an exiting process's file fails with ESRCH,
// which libstdc++'s filebuf throws from underflow (it ended a rig_bench
// series once: "basic_filebuf::underflow error reading the file: No such process").
std::string proc_text(const std::string& path) {
  std::string text;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return text;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return text;
}

ProcStats read_proc(pid_t pid) {
  ProcStats p;
  const std::string dir = "/proc/" + std::to_string(pid);
  p.peak_rss_kb = static_cast<long>(status_field(dir + "/status", "VmHWM:"));
  const std::string text = proc_text(dir + "/stat");
  const auto name_end = text.rfind(')');
  if (name_end == std::string::npos || name_end + 2 > text.size()) return p;
  std::istringstream rest(text.substr(name_end + 2));
  std::vector<std::string> f;
  std::string tok;
  while (rest >> tok) f.push_back(tok);
  // Fields after the name: state is f[0]; utime and stime are fields 14 and 15 of stat.
  if (f.size() > 12) {
    const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
    p.cpu_s = (std::stod(f[11]) + std::stod(f[12])) / ticks;
  }
  std::error_code gone;
  // increment(error_code): the range-for's ++ throws when the process exits meanwhile.
  for (std::filesystem::directory_iterator task(dir + "/task", gone), end; !gone && task != end;
       task.increment(gone)) {
    const std::string status = task->path().string() + "/status";
    const auto tid = static_cast<pid_t>(std::stol(task->path().filename().string()));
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
