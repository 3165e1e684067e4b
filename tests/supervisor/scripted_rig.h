#pragma once
// A RigSupervisor (supervisor/rig_supervisor.h) driven by a script with
// injected wall time: plant sample k has t = k T and reaches the supervisor at
// wall time origin_ns + k ms; what the supervisor sends is recorded.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "recorded_outputs.h"
#include "supervisor/rig_supervisor.h"
#include "supervisor_script.h"

namespace ehs::supervisor::test {

inline constexpr std::int64_t kScriptMs = 1'000'000;

class ScriptedRig {
 public:
  explicit ScriptedRig(const RigTimingSettings& timing, RigStart start = RigStart::kAutoRun,
                       const config::SupervisorConfig& config = config::SupervisorConfig())
      : rig(config, 10.0, timing, start, "narc", out) {}

  LoopStamp stamp(std::uint64_t k) const {
    return {k, static_cast<double>(k) * kSampleTime,
            origin_ns + static_cast<std::int64_t>(k) * kScriptMs, run_id};
  }

  // Sample k arrives (not before its own origin time); repeat: a lockstep
  // re-send of the pending sample (the node's duplicate).
  void sensor(std::uint64_t k, bool repeat = false) {
    plant::SensorSample m;
    m.seq = k;
    m.t = stamp(k).sample_time_s;
    m.p1 = kNominalP1;
    m.p2 = kNominalP2;
    now = std::max(now, stamp(k).origin_time_ns);
    rig.on_sensor(SensorArrival{stamp(k), m, repeat}, now);
  }

  void request(std::uint64_t k, double u, bool repeat = false, std::string law = "narc") {
    RequestArrival r;
    r.stamp = stamp(k);
    r.u_ma = u;
    r.law = std::move(law);
    r.finite = std::isfinite(u);
    r.repeat = repeat;
    rig.on_request(r, now);
  }

  // Sample k and the request answering it.
  void answered(std::uint64_t k, double u) {
    sensor(k);
    request(k, u);
  }

  // Samples from..from+n-1 of a healthy loop, one a period from now: sensor,
  // filtered state, a request of u_ma, a poll half a period later.
  void run(std::uint64_t from, std::uint64_t n, double u_ma = 1.0) {
    origin_ns = now - static_cast<std::int64_t>(from) * kScriptMs;
    for (std::uint64_t k = from; k < from + n; ++k, now += kScriptMs) {
      sensor(k);
      rig.on_filtered(k, now);
      request(k, u_ma);
      rig.poll(now + kScriptMs / 2);
    }
  }

  // Polls each period until the mode is FAULT: the wall time that took, or -1.
  std::int64_t until_fault(std::int64_t limit) {
    const std::int64_t from = now;
    for (; now - from <= limit; now += kScriptMs) {
      rig.poll(now);
      if (rig.mode() == Mode::kFault) return now - from;
    }
    return -1;
  }

  void command(CommandKind kind, std::string law = {}) {
    rig.on_command(RigCommand{next_id++, static_cast<std::uint32_t>(kind), std::move(law), "test",
                              false, ""},
                   now);
  }

  const RigValveCommand& last() const { return out.commands.back(); }

  RecordedOutputs out;
  RigSupervisor rig;
  std::int64_t now = 0;
  // Wall time of sample 0 of the current plant run, and that run's id.
  std::int64_t origin_ns = 0;
  std::uint64_t run_id = 0;
  std::uint64_t next_id = 1;
};

}  // namespace ehs::supervisor::test
