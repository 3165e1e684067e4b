#pragma once
// The in-process valve loop (ehs-sim): the same objects the distributed rig
// runs in four processes, wired directly. Per sample k, in this order (the
// contract the lockstep rig reproduces bit for bit):
//
//   t_k    = k T
//   sample = sensors.sample(plant.state(), t_k, k)        plant process
//   f      = filter.filter(sample)                        sensor-filter process
//   r      = reference.at(t_k);  out = law.update(f, r, T) controller process
//   cmd    = supervisor.step(t_k, sample, out.u_ma)       supervisor process
//   plant.step(cmd, T)                                    plant process (ZOH of cmd)

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "idl/ehs_config.pb.h"
#include "run/loop_sample.h"
#include "run/tracking_metrics.h"

namespace ehs::sim {

using run::LoopSample;
using run::SampleCallback;
using run::TrackingMetrics;

struct RunOptions {
  double settle_time_s = run::kDefaultSettleTimeS;  // start of the "after the transient" window
  SampleCallback on_sample;                         // optional, called once per sample
};

struct RunResult {
  std::string scenario;
  std::string law;
  TrackingMetrics metrics;
  std::string active_law;  // the supervisor's at the end (after the scheduled switches)
};

// Runs the scenario with the named law ("pid", "drc", "narc"). Deterministic:
// the same scenario (including the sensor seed) gives bit-identical samples.
RunResult run_closed_loop(const config::Scenario& scenario, std::string_view law,
                          const RunOptions& options = {});

}  // namespace ehs::sim
