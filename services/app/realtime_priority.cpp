#include "services/app/realtime_priority.h"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "services/app/log_line.h"

namespace ehs::services {
namespace {

// What step 1 found, for step 2's line: the process's memory lock (errno, 0 = locked).
int g_mlock_errno = 0;

// The calling thread only (Linux applies the policy per thread); errno, 0 = on.
int enter_sched_fifo(const config::RigConfig& rig) {
  sched_param p{};
  p.sched_priority = static_cast<int>(rig.realtime_priority());
  return sched_setscheduler(0, SCHED_FIFO, &p) != 0 ? errno : 0;
}

void report(const char* service, int fifo_errno) {
  const std::string line = realtime_fallback_line(g_mlock_errno, fifo_errno);
  if (!line.empty()) log_line(service, line);
}

// Without data-sharing the loop samples arrive on the participant's receive
// threads (the shared-memory or UDP transport's listeners), which exist as
// soon as the participant does: they must be raised from the start.
bool receive_threads_carry_the_loop(const config::RigConfig& rig) {
  return rig.transport() != config::RigConfig::DATA_SHARING;
}

}  // namespace

std::string realtime_fallback_line(int mlock_errno, int fifo_errno) {
  const std::string mlock = mlock_errno == 0 ? ""
                                             : std::string("mlockall: ") + std::strerror(mlock_errno) +
                                                   " (needs a memlock ulimit or CAP_IPC_LOCK)";
  if (fifo_errno != 0) {
    return std::string("real-time scheduling refused (SCHED_FIFO: ") + std::strerror(fifo_errno) +
           ", needs CAP_SYS_NICE" + (mlock.empty() ? "" : "; " + mlock) +
           "); running with normal scheduling";
  }
  return mlock.empty() ? "" : "SCHED_FIFO on, memory not locked (" + mlock + ")";
}

void apply_realtime_priority(const config::RigConfig& rig, const char* service) {
  if (rig.realtime_priority() == 0) return;
  // MCL_ONFAULT: lock pages as they are touched instead of faulting in every
  // mapping (8 MB thread stacks, DDS pools), which took each service from
  // ~25 MB to ~110 MB resident.
#ifdef MCL_ONFAULT
  constexpr int kLockFlags = MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT;
#else
  constexpr int kLockFlags = MCL_CURRENT | MCL_FUTURE;
#endif
  g_mlock_errno = mlockall(kLockFlags) != 0 ? errno : 0;
  if (receive_threads_carry_the_loop(rig)) report(service, enter_sched_fifo(rig));
}

void raise_loop_thread_priority(const config::RigConfig& rig, const char* service) {
  if (rig.realtime_priority() == 0 || receive_threads_carry_the_loop(rig)) return;
  report(service, enter_sched_fifo(rig));
}

}  // namespace ehs::services
