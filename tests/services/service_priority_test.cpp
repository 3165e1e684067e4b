// The two-step real-time scheduling of the services (realtime_priority.h): the
// loop thread and the threads it creates afterwards run SCHED_FIFO, threads
// that existed before (the DDS participant's event and receive threads)
// keep normal scheduling; over UDP the first step already raises it.

#include <sched.h>

#include <atomic>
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

TEST(ServicePriority, SharedMemoryRaisesOnlyAfterTheParticipant) {
  if (!can_use_sched_fifo()) GTEST_SKIP() << "SCHED_FIFO needs CAP_SYS_NICE";
  on_fresh_thread([] {
    const config::RigConfig rig = rig_with(config::RigConfig::SHARED_MEMORY, 20);
    apply_realtime_priority(rig, "test");
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER) << "step 1 must not raise on shared memory";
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

TEST(ServicePriority, UdpRaisesAtStartUpBecauseReceiveThreadsCarryTheLoop) {
  if (!can_use_sched_fifo()) GTEST_SKIP() << "SCHED_FIFO needs CAP_SYS_NICE";
  on_fresh_thread([] {
    const config::RigConfig rig = rig_with(config::RigConfig::UDP, 20);
    apply_realtime_priority(rig, "test");
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
    EXPECT_EQ(policy_of_new_thread(), SCHED_FIFO);
  });
}

TEST(ServicePriority, PriorityZeroLeavesSchedulingAlone) {
  on_fresh_thread([] {
    for (const auto transport : {config::RigConfig::SHARED_MEMORY, config::RigConfig::UDP}) {
      const config::RigConfig rig = rig_with(transport, 0);
      apply_realtime_priority(rig, "test");
      raise_loop_thread_priority(rig, "test");
      EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
    }
  });
}

}  // namespace
}  // namespace ehs::services
