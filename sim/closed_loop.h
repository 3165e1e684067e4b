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

#include "controller/control_output.h"
#include "controller/filtered_state.h"
#include "controller/reference_sample.h"
#include "idl/ehs_config.pb.h"
#include "plant_sim/plant_state.h"
#include "plant_sim/sensor_sample.h"
#include "sim/tracking_metrics.h"

namespace ehs::sim {

// Everything known about one sample, for traces and recordings.
struct LoopSample {
  std::uint64_t k = 0;
  double t = 0.0;
  control::ReferenceSample reference;
  plant::PlantState truth;        // true plant state at t_k
  double load_force_n = 0.0;      // true fL at t_k
  double true_xb3 = 0.0;          // true (A1 p1 - A2 p2)/m
  plant::SensorSample sensor;
  control::FilteredState filtered;
  control::ControlOutput control;
  double u_applied_ma = 0.0;      // what the plant holds over [t_k, t_k + T)
};

using SampleCallback = std::function<void(const LoopSample&)>;

struct RunOptions {
  double settle_time_s = 1.0;      // start of the "after the transient" error window
  SampleCallback on_sample;        // optional, called once per sample
};

struct RunResult {
  std::string scenario;
  std::string law;
  TrackingMetrics metrics;
};

// Runs the scenario with the named law ("pid", "drc", "narc"). Deterministic:
// the same scenario (including the sensor seed) gives bit-identical samples.
RunResult run_closed_loop(const config::Scenario& scenario, std::string_view law,
                          const RunOptions& options = {});

}  // namespace ehs::sim
