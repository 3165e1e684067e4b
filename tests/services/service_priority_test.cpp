// The two-step real-time scheduling of the services (realtime_priority.h): the
// loop thread and the threads it creates afterwards run SCHED_FIFO, threads
// that existed before (the DDS participant's event and receive threads)
// keep normal scheduling with data-sharing; without it (shared-memory
// transport, UDP) the first step already raises it.

#include <linux/capability.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "fresh_thread.h"

#include "services/app/realtime_priority.h"

namespace ehs::services {
namespace {

using testing_support::on_fresh_thread;

int policy_of_new_thread() {
  std::atomic<int> policy{-1};
  std::thread([&policy] { policy = sched_getscheduler(0); }).join();
  return policy.load();
}

bool can_use_sched_fifo() {
  sched_param p{};
  p.sched_priority = 1;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) return false;
  sched_param normal{};
  sched_setscheduler(0, SCHED_OTHER, &normal);
  return true;
}


config::RigConfig rig_with(config::RigConfig::Transport transport, unsigned priority) {
  config::RigConfig rig;
  rig.set_transport(transport);
  rig.set_realtime_priority(priority);
  return rig;
}

TEST(ServicePriority, DataSharingRaisesOnlyAfterTheParticipant) {
  if (!can_use_sched_fifo()) GTEST_SKIP() << "SCHED_FIFO needs CAP_SYS_NICE";
  on_fresh_thread([] {
    const config::RigConfig rig = rig_with(config::RigConfig::DATA_SHARING, 20);
    apply_realtime_priority(rig, "test");
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER) << "step 1 must not raise with data-sharing";
    std::atomic<bool> release{false};
    std::atomic<int> earlier_policy{-1};
    std::thread earlier([&] {  // stands for the participant's event thread
      while (!release) std::this_thread::yield();
      earlier_policy = sched_getscheduler(0);
    });
    raise_loop_thread_priority(rig, "test");
    sched_param p{};
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
    sched_getparam(0, &p);
    EXPECT_EQ(p.sched_priority, 20);
    EXPECT_EQ(policy_of_new_thread(), SCHED_FIFO) << "a reader's listener created now inherits it";
    release = true;
    earlier.join();
    EXPECT_EQ(earlier_policy.load(), SCHED_OTHER);
  });
}

TEST(ServicePriority, WithoutDataSharingRaisesAtStartUpBecauseReceiveThreadsCarryTheLoop) {
  if (!can_use_sched_fifo()) GTEST_SKIP() << "SCHED_FIFO needs CAP_SYS_NICE";
  for (const auto transport : {config::RigConfig::SHARED_MEMORY, config::RigConfig::UDP}) {
    on_fresh_thread([transport] {
      const config::RigConfig rig = rig_with(transport, 20);
      apply_realtime_priority(rig, "test");
      EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO) << config::RigConfig::Transport_Name(transport);
      EXPECT_EQ(policy_of_new_thread(), SCHED_FIFO);
    });
  }
}

TEST(ServicePriority, PriorityZeroLeavesSchedulingAlone) {
  on_fresh_thread([] {
    for (const auto transport : {config::RigConfig::SHARED_MEMORY, config::RigConfig::UDP,
                                 config::RigConfig::DATA_SHARING}) {
      const config::RigConfig rig = rig_with(transport, 0);
      apply_realtime_priority(rig, "test");
      raise_loop_thread_priority(rig, "test");
      EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
    }
  });
}

TEST(ServicePriority, TheFallbackLineSaysWhatWasRefusedAndWhatIsNeeded) {
  EXPECT_EQ(realtime_fallback_line(0, 0), "");
  const std::string both = realtime_fallback_line(ENOMEM, EPERM);
  EXPECT_NE(both.find("real-time scheduling refused (SCHED_FIFO: "), std::string::npos) << both;
  EXPECT_NE(both.find("needs CAP_SYS_NICE"), std::string::npos) << both;
  EXPECT_NE(both.find("mlockall: "), std::string::npos) << both;
  EXPECT_NE(both.find("running with normal scheduling"), std::string::npos) << both;
  const std::string fifo = realtime_fallback_line(0, EPERM);
  EXPECT_EQ(fifo.find("mlockall"), std::string::npos) << fifo;
  const std::string mlock = realtime_fallback_line(ENOMEM, 0);
  EXPECT_NE(mlock.find("SCHED_FIFO on, memory not locked"), std::string::npos) << mlock;
}

// Drops CAP_SYS_NICE and CAP_IPC_LOCK from this process (a compose service
// without cap_add, a user without root) and zeroes RLIMIT_RTPRIO and
// RLIMIT_MEMLOCK, as the container of a host that refuses them has.
bool drop_realtime_rights() {
  __user_cap_header_struct head{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2] = {};
  if (syscall(SYS_capget, &head, data) != 0) return false;
  for (const int cap : {CAP_SYS_NICE, CAP_IPC_LOCK}) {
    data[cap / 32].effective &= ~(1u << (cap % 32));
    data[cap / 32].permitted &= ~(1u << (cap % 32));
  }
  if (syscall(SYS_capset, &head, data) != 0) return false;
  const rlimit zero{0, 0};
  return setrlimit(RLIMIT_RTPRIO, &zero) == 0 && setrlimit(RLIMIT_MEMLOCK, &zero) == 0;
}

// The fallback path, in a child process without the rights: both steps run,
// the service keeps normal scheduling, and the log has exactly one line
// saying so, for every transport.
TEST(ServicePriority, WithoutTheRightsOneLineAndNormalScheduling) {
  for (const auto transport : {config::RigConfig::SHARED_MEMORY, config::RigConfig::UDP,
                               config::RigConfig::DATA_SHARING}) {
    char path[] = "/tmp/ehs-priority-XXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      dup2(fd, STDERR_FILENO);
      if (!drop_realtime_rights()) _exit(10);
      const config::RigConfig rig = rig_with(transport, 50);
      apply_realtime_priority(rig, "ehs-test");
      raise_loop_thread_priority(rig, "ehs-test");
      _exit(sched_getscheduler(0) == SCHED_OTHER ? 0 : 11);
    }
    int status = 0;
    waitpid(child, &status, 0);
    close(fd);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::remove(path);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "10: rights not dropped, 11: not normal scheduling";
    const std::string log = text.str();
    std::size_t lines = 0;
    for (const char ch : log) lines += ch == '\n' ? 1 : 0;
    EXPECT_EQ(lines, 1u) << log;
    EXPECT_EQ(log.rfind("ehs-test: real-time scheduling refused (SCHED_FIFO: ", 0), 0u) << log;
    EXPECT_NE(log.find("; mlockall: "), std::string::npos) << log;
    EXPECT_NE(log.find("running with normal scheduling"), std::string::npos) << log;
  }
}

}  // namespace
}  // namespace ehs::services
