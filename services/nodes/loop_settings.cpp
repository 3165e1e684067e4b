#include "services/nodes/loop_settings.h"

#include <algorithm>
#include <cmath>

#include "services/app/rig_config.h"

namespace ehs::services {

LoopSettings make_loop_settings(const config::Scenario& scenario, const config::RigConfig& rig) {
  const config::RigTiming& t = rig.timing();
  LoopSettings s;
  s.lockstep = rig.clock() == config::RigConfig::LOCKSTEP;
  s.sample_time_s = scenario.sample_time_s();
  // Same count as sim/closed_loop.cpp, so lockstep runs the same samples.
  s.steps = static_cast<std::uint64_t>(std::llround(scenario.duration_s() / s.sample_time_s));
  s.period_ns = to_ns(s.sample_time_s);
  s.thresholds = {to_ns(t.late_threshold_s()), to_ns(t.too_late_threshold_s()), !s.lockstep};
  s.watchdog_ns = to_ns(t.watchdog_period_s());
  s.resend_ns = to_ns(t.lockstep_resend_s());
  s.stall_ns = to_ns(t.lockstep_stall_timeout_s());
  s.lockstep_poll_ns = std::min(std::min(s.resend_ns, s.stall_ns) / kLockstepPollsPerInterval,
                                kLockstepPollCeilingNs);
  s.startup_ns = to_ns(t.startup_timeout_s());
  s.max_missed_requests = t.max_missed_requests();
  s.max_held_commands = t.max_held_commands();
  s.late_answer_periods = s.lockstep ? 0 : t.late_answer_periods();
  s.sequence.ahead = t.sequence_window();
  s.sequence.wall_period_ns = s.lockstep ? 0 : s.period_ns;
  s.sequence.sample_time_s = s.sample_time_s;
  s.sequence.stamp_tolerance_s = t.stamp_tolerance_s();
  s.sequence.samples = s.steps;
  s.sequence.resync_samples = t.sequence_resync_samples();
  return s;
}

}  // namespace ehs::services
