// What rig_bench reads from /proc (bench/services/proc_stats.h): the figures
// of a live process, zeros for a gone one, and never an exception from a
// file that cannot be read (an exiting process's files fail with ESRCH; a
// directory fails the same way with EISDIR, which is what the test uses).
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "bench/services/proc_stats.h"

namespace ehs::bench {
namespace {

TEST(ProcStats, AFileThatFailsToReadGivesNothingAndNoException) {
  // std::ifstream + istreambuf_iterator threw here ("basic_filebuf::underflow
  // error reading the file"), as it did for a rig process that exited.
  std::string text = "unchanged";
  EXPECT_NO_THROW(text = proc_text("/proc/self/task"));
  EXPECT_TRUE(text.empty());
  EXPECT_TRUE(proc_text("/proc/self/no such file").empty());
}

TEST(ProcStats, ALiveProcessHasFiguresAndAGoneOneZeros) {
  const ProcStats self = read_proc(getpid());
  EXPECT_GT(self.peak_rss_kb, 0);
  EXPECT_FALSE(self.thread_switches.empty());
  EXPECT_FALSE(proc_text("/proc/self/stat").empty());

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);  // reaped: its /proc entry is gone
  const ProcStats gone = read_proc(child);
  EXPECT_EQ(gone.peak_rss_kb, 0);
  EXPECT_EQ(gone.cpu_s, 0.0);
  EXPECT_TRUE(gone.thread_switches.empty());
}

}  // namespace
}  // namespace ehs::bench
