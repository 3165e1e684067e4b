// SensorModel: seeded Gaussian noise and quantisation of x1, x2, p1, p2.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "plant_sim/sensor_model.h"

namespace ehs::plant {
namespace {

PlantState some_state() {
  PlantState s;
  s.x1 = 0.0123456;
  s.x2 = -0.0456;
  s.p1 = 2.4321e6;
  s.p2 = 3.5432e6;
  return s;
}

config::SensorModel noisy(std::uint64_t seed) {
  config::SensorModel cfg;
  cfg.set_noise_enabled(true);
  cfg.set_seed(seed);
  return cfg;
}

std::vector<SensorSample> samples(SensorModel* m, int n) {
  std::vector<SensorSample> out;
  for (int k = 0; k < n; ++k) {
    out.push_back(m->sample(some_state(), k * 1e-3, static_cast<std::uint64_t>(k)));
  }
  return out;
}

bool same(const SensorSample& a, const SensorSample& b) {
  return a.x1 == b.x1 && a.x2 == b.x2 && a.p1 == b.p1 && a.p2 == b.p2;
}

TEST(SensorModel, WithoutNoiseOrQuantisationItPassesTheStateThrough) {
  SensorModel m{config::SensorModel()};
  const SensorSample y = m.sample(some_state(), 0.125, 125);
  EXPECT_EQ(y.seq, 125u);
  EXPECT_EQ(y.t, 0.125);
  EXPECT_EQ(y.x1, some_state().x1);
  EXPECT_EQ(y.x2, some_state().x2);
  EXPECT_EQ(y.p1, some_state().p1);
  EXPECT_EQ(y.p2, some_state().p2);
}

TEST(SensorModel, SameSeedGivesIdenticalSamplesAndResetRepeatsThem) {
  SensorModel a(noisy(42));
  SensorModel b(noisy(42));
  const auto sa = samples(&a, 1000);
  const auto sb = samples(&b, 1000);
  for (std::size_t i = 0; i < sa.size(); ++i) ASSERT_TRUE(same(sa[i], sb[i])) << i;
  a.reset();
  const auto again = samples(&a, 1000);
  for (std::size_t i = 0; i < sa.size(); ++i) ASSERT_TRUE(same(sa[i], again[i])) << i;
}

TEST(SensorModel, DifferentSeedsGiveDifferentSamples) {
  SensorModel a(noisy(1));
  SensorModel b(noisy(2));
  const auto sa = samples(&a, 100);
  const auto sb = samples(&b, 100);
  int equal = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) equal += same(sa[i], sb[i]) ? 1 : 0;
  EXPECT_EQ(equal, 0);
}

TEST(SensorModel, NoiseHasTheConfiguredSigmaAndZeroMean) {
  SensorModel m(noisy(7));  // defaults: 1 um, 1 mm/s, 50 kPa (model doc section 4)
  const int n = 20000;
  const auto y = samples(&m, n);
  const PlantState s = some_state();
  auto check = [&](auto field, double truth, double sigma, const char* name) {
    double sum = 0.0;
    double sum2 = 0.0;
    for (const auto& v : y) {
      const double e = field(v) - truth;
      sum += e;
      sum2 += e * e;
    }
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    // Standard errors are sigma/sqrt(n) = 0.7 % for the mean and 0.5 % for
    // sigma; the bounds are about 7 of them.
    EXPECT_NEAR(mean, 0.0, 0.05 * sigma) << name;
    EXPECT_NEAR(sd, sigma, 0.04 * sigma) << name;
  };
  check([](const SensorSample& v) { return v.x1; }, s.x1, 1e-6, "x1");
  check([](const SensorSample& v) { return v.x2; }, s.x2, 1e-3, "x2");
  check([](const SensorSample& v) { return v.p1; }, s.p1, 50e3, "p1");
  check([](const SensorSample& v) { return v.p2; }, s.p2, 50e3, "p2");
}

TEST(SensorModel, QuantisationRoundsToTheNearestStep) {
  config::SensorModel cfg;
  cfg.set_position_quantum_m(1e-5);
  cfg.set_velocity_quantum_m_per_s(1e-3);
  cfg.set_pressure_quantum_pa(1e4);
  SensorModel m(cfg);
  const SensorSample y = m.sample(some_state(), 0.0, 0);
  EXPECT_DOUBLE_EQ(y.x1, 0.01235);   // 0.0123456 -> nearest 10 um
  EXPECT_DOUBLE_EQ(y.x2, -0.046);    // -0.0456 -> nearest 1 mm/s
  EXPECT_DOUBLE_EQ(y.p1, 2.43e6);    // 2.4321 MPa -> nearest 10 kPa
  EXPECT_DOUBLE_EQ(y.p2, 3.54e6);
}

TEST(SensorModel, NoisyQuantisedValuesStayOnTheGrid) {
  config::SensorModel cfg = noisy(3);
  cfg.set_pressure_quantum_pa(1e4);
  SensorModel m(cfg);
  for (const auto& y : samples(&m, 200)) {
    const double steps = y.p1 / 1e4;
    EXPECT_NEAR(steps, std::round(steps), 1e-6);
  }
}

}  // namespace
}  // namespace ehs::plant
