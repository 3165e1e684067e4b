// PID in isolation: proportional action, anti-windup, filtered derivative,
// bumpless take-over.

#include <cmath>

#include <gtest/gtest.h>

#include "controller/pid_controller.h"

namespace ehs::control {
namespace {

constexpr double kT = 1e-3;
constexpr double kLimit = 10.0;

config::PidGains gains(double kp, double ki, double kd) {
  config::PidGains g;
  g.set_kp_ma_per_m(kp);
  g.set_ki_ma_per_m_s(ki);
  g.set_kd_ma_s_per_m(kd);
  return g;
}

FilteredState at(double x1, double x2 = 0.0) {
  FilteredState f;
  f.x1 = x1;
  f.x2 = x2;
  return f;
}

TEST(PidController, ProportionalActionOnTheErrorInMetres) {
  PidController pid(gains(150, 0, 0), kLimit, kT);
  ReferenceSample r;
  r.xd = 0.01;
  const auto out = pid.update(at(0.0), r, kT);
  EXPECT_NEAR(out.u_ma, 1.5, 1e-12);  // 150 mA/m * 10 mm
  EXPECT_NEAR(out.telemetry.z1, -0.01, 1e-15);
}

TEST(PidController, SaturatesAndDoesNotWindUp) {
  PidController pid(gains(1000, 1000, 0), kLimit, kT);
  ReferenceSample r;
  r.xd = 0.1;  // 100 mA of P action: deep saturation
  for (int k = 0; k < 5000; ++k) {
    const auto out = pid.update(at(0.0), r, kT);
    ASSERT_LE(std::abs(out.u_ma), kLimit);
  }
  // Error reverses: without windup the output leaves saturation at once.
  r.xd = -0.001;
  const auto out = pid.update(at(0.0), r, kT);
  EXPECT_LT(out.u_ma, 0.0);
}

TEST(PidController, DerivativeIsFilteredAndHasNoKick) {
  PidController pid(gains(0, 0, 1.0), kLimit, kT);
  ReferenceSample r;
  r.xd = 0.5;
  EXPECT_EQ(pid.update(at(0.0), r, kT).u_ma, 0.0);  // first sample: no derivative kick
  // A ramp of the error at 1 mm/s: the filtered derivative converges to 1e-3 * Kd.
  double u = 0.0;
  for (int k = 1; k < 200; ++k) {
    r.xd = 0.5 + 1e-3 * k * kT;
    u = pid.update(at(0.0), r, kT).u_ma;
  }
  EXPECT_NEAR(u, 1e-3, 1e-6);
}

TEST(PidController, TakeOverContinuesFromTheAppliedCurrent) {
  PidController pid(gains(150, 1, 0.2), kLimit, kT);
  ReferenceSample r;
  r.xd = 0.004;
  r.xd1 = 0.03;
  const auto x = at(0.0, 0.029);
  pid.take_over(x, r, 3.7);
  const auto out = pid.update(x, r, kT);
  EXPECT_NEAR(out.u_ma, 3.7, 0.01);
}

}  // namespace
}  // namespace ehs::control
