#include "services/app/service_loop.h"

#include "services/app/rig_config.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"

namespace ehs::services {

LoopEnd run_service_loop(DdsParticipant& dds, const ServiceOptions& o, const ServiceConfig& c,
                         CutOffWatch& cut_off, std::chrono::nanoseconds period,
                         const ServiceLoopHooks& hooks) {
  const std::int64_t t_activate = wall_clock_ns();
  const std::int64_t stats_ns = to_ns(c.rig.timing().stats_period_s());
  std::int64_t next_stats = t_activate + stats_ns;
  LoopEnd end = LoopEnd::kStopped;
  run_until_stopped(period, o.duration_s, [&](std::int64_t now) {
    dds.assert_liveliness();  // this loop is alive (MANUAL_BY_PARTICIPANT writers)
    if (now - t_activate > c.settings.startup_ns &&
        (!hooks.received_any() || !dds.qos_mismatches().unmatched_readers().empty())) {
      // No first sample, or an input whose writers all offer incompatible
      // QoS (it would never deliver one, whatever the other inputs do).
      end = LoopEnd::kStartupTimeout;
      return false;
    }
    if (!cut_off.ok(now)) {
      end = LoopEnd::kCutOff;
      return false;
    }
    if (hooks.poll) hooks.poll(now);
    if (now >= next_stats) {
      hooks.publish_stats(now);
      next_stats = now + stats_ns;
    }
    return true;
  });
  return end;
}

int finish_service(const char* service, ServiceReporter& report, LoopEnd end,
                   const std::string& inputs, const ServiceConfig& c,
                   const msg::TimingStats& final_stats, const CutOffWatch& cut_off,
                   const std::string& detail) {
  if (end == LoopEnd::kStartupTimeout) {
    std::string what = "no " + inputs + " within " +
                       seconds_text(c.rig.timing().startup_timeout_s());
    const std::string qos = report.qos_mismatches();
    if (!qos.empty()) what += "; incompatible QoS: " + qos;
    log_line(service, what);
    report.state(msg::LIFECYCLE_FAILED, what);
    return kExitStartupTimeout;
  }
  log_line(service, describe(final_stats));
  if (end == LoopEnd::kCutOff) {
    report.state(msg::LIFECYCLE_FAILED, cut_off.what());
    return kExitCutOff;
  }
  report.state(msg::LIFECYCLE_INACTIVE, detail);
  return kExitOk;
}

}  // namespace ehs::services
