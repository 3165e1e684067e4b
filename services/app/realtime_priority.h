#pragma once
// Real-time scheduling when the rig config asks for it (realtime_priority >
// 0), in two steps: Fast DDS 2.9 has no per-thread settings, and a thread
// inherits the policy of the thread that creates it. A refusal (no
// CAP_SYS_NICE, no memlock ulimit: a container without them, a user without
// root) is one line on stderr, realtime_fallback_line(), and the service
// carries on with normal scheduling.

#include <string>

#include "idl/ehs_rig.pb.h"

namespace ehs::services {

// Step 1, at start-up: locks memory; without data-sharing (SHARED_MEMORY,
// UDP) also SCHED_FIFO at once, since the participant's receive threads
// carry the loop samples there.
void apply_realtime_priority(const config::RigConfig& rig, const char* service);
// Step 2, right after the DDS participant exists and before any reader: with
// transport DATA_SHARING, SCHED_FIFO for the calling (loop) thread, so the
// readers' data-sharing listeners, which carry the loop samples, inherit it,
// while the participant's own threads stay at normal priority: its event
// thread re-arms the deadline timers on every sample and would otherwise
// compete with the loop for the CPU (measured in docs/benchmarks.md).
void raise_loop_thread_priority(const config::RigConfig& rig, const char* service);

// The one line a service logs when real-time scheduling is refused in part or
// in whole, from the errno of mlockall and of sched_setscheduler (0 = it
// worked); empty when both worked.
std::string realtime_fallback_line(int mlock_errno, int fifo_errno);

}  // namespace ehs::services
