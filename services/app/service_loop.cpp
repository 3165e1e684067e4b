#include "services/app/service_loop.h"

#include <thread>
#include <vector>

#include "services/app/exit_codes.h"
#include "services/app/log_line.h"
#include "services/app/rig_config.h"
#include "services/app/stop_signal.h"
#include "services/timing/topic_monitor.h"
#include "services/timing/wall_clock.h"

namespace ehs::services {

bool run_until_stopped(std::chrono::nanoseconds period, double duration_s,
                       const std::function<bool(std::int64_t now_ns, std::uint64_t tick)>& body) {
  const auto start = std::chrono::steady_clock::now();
  const auto limit = std::chrono::duration<double>(duration_s);
  std::uint64_t tick = 0;
  while (!stop_requested()) {
    if (duration_s > 0 && std::chrono::steady_clock::now() - start >= limit) return true;
    if (!body(wall_clock_ns(), tick)) return false;
    ++tick;
    std::this_thread::sleep_until(start + period * tick);
    const auto current = static_cast<std::uint64_t>((std::chrono::steady_clock::now() - start) / period);
    if (current > tick) tick = current;  // fell behind: skip, never burst
  }
  return true;
}

std::string handshake_stalled_text(const std::vector<std::string>& stalled, double timeout_s) {
  std::string who;
  for (const std::string& n : stalled) who += (who.empty() ? "" : ", ") + n;
  return "DDS-Security handshake with " + who + " not finished " + seconds_text(timeout_s) +
         " after discovery (Fast DDS 2.9.1, docs/security.md \"Known limits\")";
}

LoopEnd run_service_loop(DdsParticipant& dds, const ServiceOptions& o, const ServiceConfig& c,
                         CutOffWatch& cut_off, std::chrono::nanoseconds period,
                         const ServiceLoopHooks& hooks) {
  const std::int64_t t_activate = hooks.activated_ns != 0 ? hooks.activated_ns : wall_clock_ns();
  const std::int64_t stats_ns = to_ns(c.rig.timing().stats_period_s());
  std::int64_t next_stats = t_activate + stats_ns;
  LoopEnd end = LoopEnd::kStopped;
  std::vector<std::string> stalled;
  const std::function<bool()> inputs_ready =
      hooks.loop_inputs_ready ? hooks.loop_inputs_ready : hooks.received_any;
  run_until_stopped(period, o.duration_s, [&](std::int64_t now, std::uint64_t tick) {
    if (hooks.finished && hooks.finished()) {
      end = LoopEnd::kFinished;
      return false;
    }
    dds.assert_liveliness();  // this loop is alive (MANUAL_BY_PARTICIPANT writers)
    if (now - t_activate <= c.settings.startup_ns && !inputs_ready()) {
      // Only while waiting for an input: a stranger named like a rig process
      // must not end a loop that runs.
      stalled = dds.stalled_handshakes(now);
      if (!stalled.empty()) {
        end = LoopEnd::kHandshakeStalled;
        return false;
      }
    }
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
    if (hooks.poll) hooks.poll(now, tick);
    if (now >= next_stats) {
      if (hooks.publish_stats) hooks.publish_stats(now);
      next_stats = now + stats_ns;
    }
    return true;
  });
  if (end == LoopEnd::kHandshakeStalled) {
    log_line(dds.name().c_str(),
             handshake_stalled_text(stalled, c.rig.security().handshake_timeout_s()));
  } else if (!inputs_ready()) {
    // Which endpoint never paired (or paired and stayed silent), while every
    // endpoint still exists: at the start-up timeout, or stopped by ehs-rig
    // because another service timed out first.
    log_line(dds.name().c_str(), "no input received; DDS endpoints: " + dds.discovery_summary());
  }
  return end;
}

int finish_service(const char* service, ServiceReporter& report, LoopEnd end,
                   const std::string& inputs, const ServiceConfig& c,
                   const msg::TimingStats& final_stats, const CutOffWatch& cut_off,
                   const std::string& detail, const std::string& waiting) {
  if (end == LoopEnd::kHandshakeStalled) {
    report.state(msg::LIFECYCLE_FAILED, "a DDS-Security handshake never finished");
    return kExitHandshakeStalled;
  }
  if (end == LoopEnd::kStartupTimeout) {
    std::string what = "no " + inputs + " within " +
                       seconds_text(c.rig.timing().startup_timeout_s()) + waiting;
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
  report.state(end == LoopEnd::kFinished ? msg::LIFECYCLE_FINISHED : msg::LIFECYCLE_INACTIVE,
               detail);
  return kExitOk;
}

}  // namespace ehs::services
