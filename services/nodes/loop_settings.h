#pragma once
// The numbers the loop logic needs, taken once from the scenario (sample time,
// duration) and the rig config (clock, timing), in integer nanoseconds.

#include <cstdint>

#include "idl/ehs_config.pb.h"
#include "idl/ehs_rig.pb.h"
#include "services/timing/sequence_guard.h"
#include "services/timing/timing_classifier.h"

namespace ehs::services {

// Lockstep polls per interval the poll serves (the re-send, the stall
// timeout): each comes at most a tenth late. At most 10 ms whatever they
// are: a tenth of the supervisor's 100 ms status period.
inline constexpr std::int64_t kLockstepPollsPerInterval = 10;
inline constexpr std::int64_t kLockstepPollCeilingNs = 10'000'000;

struct LoopSettings {
  bool lockstep = true;
  double sample_time_s = 0.0;     // T
  std::uint64_t steps = 0;        // samples in the scenario: round(duration / T), as ehs-sim
  std::int64_t period_ns = 0;     // T in ns (real-time tick)
  TimingThresholds thresholds;    // arrival verdicts (ages judged in real time only)
  std::int64_t watchdog_ns = 0;
  std::int64_t resend_ns = 0;     // lockstep re-send of the pending sensor sample
  // Lockstep: how often the plant's and the supervisor's loops look after
  // what no sample triggers (re-sends, the stall watchdog, queued mode
  // commands, the status, the end). The samples step on DDS threads; a
  // finer poll only wakes the process (the 1 ms and 0.5 ms polls it replaced
  // were ~1 context switch per step, docs/benchmarks.md).
  std::int64_t lockstep_poll_ns = 0;
  std::int64_t stall_ns = 0;      // lockstep supervisor stall timeout
  std::int64_t startup_ns = 0;
  std::uint32_t max_missed_requests = 0;
  std::uint32_t max_held_commands = 0;
  std::uint32_t late_answer_periods = 0;  // real time: periods an answer may come late
  SequenceWindow sequence;        // every loop input's paired-writer sequence sanity
};

LoopSettings make_loop_settings(const config::Scenario& scenario, const config::RigConfig& rig);

}  // namespace ehs::services
