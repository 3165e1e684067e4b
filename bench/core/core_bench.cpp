// Core speed targets (docs/benchmarks.md):
//  - one NARC step under 2 us;
//  - one 20 s NARC run at least 1000x faster than real time on one core
//    (reported as the counter realtime_factor = simulated s / wall s).

#include <cmath>

#include <benchmark/benchmark.h>

#include "config/config_loader.h"
#include "config/current_limit.h"
#include "controller/control_law_factory.h"
#include "controller/reference_generator.h"
#include "sim/closed_loop.h"

namespace {

constexpr double kT = 1e-3;

void law_step(benchmark::State& state, const char* law_name) {
  const ehs::config::Scenario s = ehs::config::load_scenario("condition2_sudden_load.pbtxt");
  auto law = ehs::control::make_control_law(ehs::control::parse_law(law_name), s.controller(),
                                               ehs::config::law_current_limit_ma(s), kT);
  const ehs::control::ReferenceGenerator ref(s.reference());
  // A realistic operating point that moves, so no branch is predicted for free.
  ehs::control::FilteredState x;
  x.p1 = 2.6e6;
  x.p2 = 3.5e6;
  std::size_t k = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(k % 20000) * kT;
    const auto r = ref.at(t);
    x.t = t;
    x.x1 = r.xd + 1e-6 * std::sin(static_cast<double>(k));
    x.x2 = r.xd1;
    benchmark::DoNotOptimize(law->update(x, r, kT));
    ++k;
  }
}
BENCHMARK_CAPTURE(law_step, pid, "pid");
BENCHMARK_CAPTURE(law_step, drc, "drc");
BENCHMARK_CAPTURE(law_step, narc, "narc");

// Arg: plant sub-step in microseconds (0 = the configured default).
void closed_loop_20s(benchmark::State& state, const char* law_name) {
  ehs::config::Scenario s = ehs::config::load_scenario("condition2_sudden_load.pbtxt");
  s.mutable_sensor()->set_noise_enabled(true);
  if (state.range(0) > 0) {
    s.mutable_plant()->set_integration_substep_s(static_cast<double>(state.range(0)) * 1e-6);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(ehs::sim::run_closed_loop(s, law_name));
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      s.duration_s() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["substep_us"] = s.plant().integration_substep_s() * 1e6;
}
BENCHMARK_CAPTURE(closed_loop_20s, narc, "narc")
    ->Arg(0)->Arg(25)->Arg(50)->Arg(100)->Arg(125)->Arg(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(closed_loop_20s, pid, "pid")->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
