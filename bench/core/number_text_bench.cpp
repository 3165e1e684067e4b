// The exact number text of every trace cell (common/number_text.h) against
// the snprintf("%.17g") it replaced; the two print the same characters
// (tests/common/number_text_test.cpp).
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "common/number_text.h"

namespace {

// Values of a rig's magnitudes (positions, pressures, currents, estimates).
std::vector<double> rig_values() {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> v(4096);
  for (double& x : v) x = std::ldexp(unit(rng), static_cast<int>(rng() % 60) - 30);
  return v;
}

void BM_ExactNumber(benchmark::State& state) {
  const std::vector<double> v = rig_values();
  std::size_t i = 0;
  for (auto _ : state) {
    ehs::ExactNumber n(v[i++ % v.size()]);
    benchmark::DoNotOptimize(n.c_str());
  }
}

void BM_Snprintf17g(benchmark::State& state) {
  const std::vector<double> v = rig_values();
  std::size_t i = 0;
  char text[32];
  for (auto _ : state) {
    std::snprintf(text, sizeof text, "%.17g", v[i++ % v.size()]);
    benchmark::DoNotOptimize(text);
  }
}

}  // namespace

BENCHMARK(BM_ExactNumber);
BENCHMARK(BM_Snprintf17g);
BENCHMARK_MAIN();
