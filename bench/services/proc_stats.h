#pragma once
// What rig_bench reads from /proc about a running process and the host,
// without root: peak RSS, CPU time, context switches of all its threads, and
// the host's steal time.

#include <sys/types.h>

#include <cstdint>
#include <map>
#include <string>

namespace ehs::bench {

struct ProcStats {
  long peak_rss_kb = 0;            // VmHWM
  double cpu_s = 0;                // utime + stime of the whole process
  // Voluntary + involuntary context switches per thread id. A thread that
  // exited is no longer in /proc/PID/task: merge() keeps each thread's last
  // reading, so a process read every few ms loses only its threads' last ms.
  std::map<pid_t, std::uint64_t> thread_switches;

  std::uint64_t context_switches() const;
  // This newer reading of the same process over `this`, keeping exited threads.
  void merge(const ProcStats& newer);
};

// Zeros when the process is gone.
ProcStats read_proc(pid_t pid);

// The whole text of a /proc file; empty when it cannot be opened or read
// (the process exited meanwhile: ESRCH), never an exception.
std::string proc_text(const std::string& path);

// Time this VM's CPUs were ready but the hypervisor ran something else
// (/proc/stat "steal", summed over CPUs), s. The rig's figures move with it:
// a loop thread not run for 10 ms is 10 too-late samples whatever its priority.
double steal_seconds();

}  // namespace ehs::bench
