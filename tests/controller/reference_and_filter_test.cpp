// Reference trajectories (derivatives consistent up to the third) and the
// sensor filter's pressure low-pass.

#include <cmath>

#include <gtest/gtest.h>

#include "controller/reference_generator.h"
#include "controller/sensor_filter.h"

namespace ehs::control {
namespace {

// Central differences of xd, xd', xd'' agree with the next derivative.
void expect_consistent_derivatives(const ReferenceGenerator& g, double t0, double t1) {
  const double h = 1e-5;
  for (double t = t0; t <= t1; t += (t1 - t0) / 97) {
    const auto a = g.at(t - h), b = g.at(t + h), c = g.at(t);
    const double scale = 1.0 + std::abs(c.xd1) + std::abs(c.xd2) + std::abs(c.xd3);
    EXPECT_NEAR((b.xd - a.xd) / (2 * h), c.xd1, 1e-6 * scale) << "t=" << t;
    EXPECT_NEAR((b.xd1 - a.xd1) / (2 * h), c.xd2, 1e-5 * scale) << "t=" << t;
    EXPECT_NEAR((b.xd2 - a.xd2) / (2 * h), c.xd3, 1e-4 * scale) << "t=" << t;
  }
}

TEST(ReferenceGenerator, PaperSineByDefault) {
  const ReferenceGenerator g{config::Reference()};
  EXPECT_NEAR(g.at(2.5).xd, 0.05, 1e-12);  // 50 sin(0.2 pi t) mm peaks at t = 2.5 s
  EXPECT_NEAR(g.at(0.0).xd1, 0.05 * 0.2 * M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(g.fundamental_hz(), 0.1);
  expect_consistent_derivatives(g, 0.0, 20.0);
}

TEST(ReferenceGenerator, PointToPointIsC3WithRestAtBothEnds) {
  config::Reference r;
  auto* m = r.mutable_point_to_point();
  m->set_start_m(0.01);
  m->set_end_m(0.11);
  m->set_start_time_s(1.0);
  m->set_move_time_s(2.0);
  const ReferenceGenerator g(r);
  EXPECT_DOUBLE_EQ(g.at(0.5).xd, 0.01);
  EXPECT_NEAR(g.at(3.5).xd, 0.11, 1e-15);
  EXPECT_NEAR(g.at(2.0).xd, 0.06, 1e-12);  // symmetric: half way at half time
  for (double t : {1.0, 3.0}) {
    const auto s = g.at(t);
    EXPECT_NEAR(s.xd1, 0.0, 1e-12);
    EXPECT_NEAR(s.xd2, 0.0, 1e-12);
    EXPECT_NEAR(s.xd3, 0.0, 1e-12);
  }
  expect_consistent_derivatives(g, 1.01, 2.99);
  EXPECT_DOUBLE_EQ(g.fundamental_hz(), 0.0);
}

TEST(ReferenceGenerator, MultiSineSumsItsComponents) {
  config::Reference r;
  auto* a = r.mutable_multi_sine()->add_component();
  a->set_amplitude_m(0.02);
  a->set_frequency_hz(0.1);
  auto* b = r.mutable_multi_sine()->add_component();
  b->set_amplitude_m(0.005);
  b->set_frequency_hz(1.3);
  b->set_phase_rad(0.4);
  const ReferenceGenerator g(r);
  const double t = 0.77;
  EXPECT_NEAR(g.at(t).xd, 0.02 * std::sin(0.2 * M_PI * t) + 0.005 * std::sin(2.6 * M_PI * t + 0.4),
              1e-15);
  expect_consistent_derivatives(g, 0.0, 5.0);
}

TEST(SensorFilter, PressuresLowPassedPositionPassesThrough) {
  config::FilterParams p;  // 10 Hz
  SensorFilter f(p, 1e-3);
  plant::SensorSample s;
  s.p1 = 1e6;
  s.p2 = 2e6;
  s.x1 = 0.01;
  auto out = f.filter(s);
  EXPECT_EQ(out.p1, 1e6);  // first sample initialises the filter
  s.p1 = 2e6;
  s.x1 = 0.02;
  out = f.filter(s);
  const double alpha = std::exp(-2 * M_PI * 10 * 1e-3);
  EXPECT_NEAR(out.p1, alpha * 1e6 + (1 - alpha) * 2e6, 1e-6);
  EXPECT_EQ(out.x1, 0.02);
  // After five time constants the step has settled.
  for (int k = 0; k < 80; ++k) out = f.filter(s);
  EXPECT_NEAR(out.p1, 2e6, 0.01 * 1e6);
  p.set_pressure_filter_enabled(false);
  SensorFilter raw(p, 1e-3);
  raw.filter(s);
  s.p1 = 5e6;
  EXPECT_EQ(raw.filter(s).p1, 5e6);
}

}  // namespace
}  // namespace ehs::control
