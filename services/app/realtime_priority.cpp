#include "services/app/realtime_priority.h"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "services/app/log_line.h"

namespace ehs::services {
namespace {

// The calling thread only (Linux applies the policy per thread).
void enter_sched_fifo(const config::RigConfig& rig, const char* service) {
  sched_param p{};
  p.sched_priority = static_cast<int>(rig.realtime_priority());
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    log_line(service, std::string("SCHED_FIFO refused (needs CAP_SYS_NICE): ") +
                          std::strerror(errno) + "; running with normal scheduling");
  }
}

}  // namespace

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
  if (mlockall(kLockFlags) != 0) {
    log_line(service, std::string("mlockall refused: ") + std::strerror(errno));
  }
  if (rig.transport() == config::RigConfig::UDP) enter_sched_fifo(rig, service);
}

void raise_loop_thread_priority(const config::RigConfig& rig, const char* service) {
  if (rig.realtime_priority() == 0 || rig.transport() == config::RigConfig::UDP) return;
  enter_sched_fifo(rig, service);
}

}  // namespace ehs::services
