// Cost of one 1 ms plant step (HydraulicPlant::step at the default sub-step),
// the plant's share of the ehs-sim budget of ~1 us per control period.
// Results and the command: docs/benchmarks.md, docs/plant-model.md.

#include <benchmark/benchmark.h>

#include <cmath>

#include "common/math_constants.h"
#include "idl/ehs_config.pb.h"
#include "plant_sim/hydraulic_plant.h"

namespace {

constexpr double kSampleTime = 1e-3;  // s

// A sine-driven valve (mA) keeps the piston moving inside the stroke, with
// the spool crossing zero, like a tracking run.
double valve_current(long k) {
  return 3.0 * std::sin(ehs::kTwoPi * 0.5 * kSampleTime * static_cast<double>(k));
}

void run(benchmark::State& state, const ehs::config::PlantParams& params,
         const ehs::config::LoadProfile& load) {
  ehs::plant::HydraulicPlant plant(params, load);
  long k = 0;
  for (auto _ : state) {
    plant.step(valve_current(k++), kSampleTime);
    benchmark::DoNotOptimize(plant.state());
    if (k == 20000) {  // one 20 s run, then start over
      plant.reset();
      k = 0;
    }
  }
  state.counters["substeps_per_step"] =
      std::ceil(kSampleTime / plant.effective_substep_s() - 1e-9);
}

void BM_PlantStep_Default(benchmark::State& state) {
  run(state, ehs::config::PlantParams(), ehs::config::LoadProfile());
}

// The paper's condition 2 load: a 5 kN step at 10 s.
void BM_PlantStep_LoadStep(benchmark::State& state) {
  ehs::config::LoadProfile load;
  load.add_step();  // defaults: 5 kN at 10 s
  run(state, ehs::config::PlantParams(), load);
}

void BM_PlantStep_NoValveLag(benchmark::State& state) {
  ehs::config::PlantParams params;
  params.mutable_valve()->set_enabled(false);
  run(state, params, ehs::config::LoadProfile());
}

// Sub-step h in microseconds as the argument, to see the cost scale with 1/h.
void BM_PlantStep_Substep(benchmark::State& state) {
  ehs::config::PlantParams params;
  params.set_integration_substep_s(static_cast<double>(state.range(0)) * 1e-6);
  run(state, params, ehs::config::LoadProfile());
}

}  // namespace

BENCHMARK(BM_PlantStep_Default);
BENCHMARK(BM_PlantStep_LoadStep);
BENCHMARK(BM_PlantStep_NoValveLag);
BENCHMARK(BM_PlantStep_Substep)->Arg(20)->Arg(40)->Arg(50)->Arg(100)->Arg(200);

BENCHMARK_MAIN();
