// The discrete disturbance estimator and the sliding-mode observer in isolation.

#include <cmath>

#include <gtest/gtest.h>

#include "controller/disturbance_estimator.h"
#include "controller/sliding_mode_observer.h"

namespace ehs::control {
namespace {

constexpr double kT = 1e-3;

TEST(DisturbanceEstimator, OneSampleLateDifferenceOfDemandAndAcceleration) {
  DisturbanceEstimator dde;
  EXPECT_EQ(dde.estimate(), 0.0);  // dhat(0) = 0
  dde.advance(2.0, 5.0);
  EXPECT_EQ(dde.estimate(), -3.0);  // dhat(k+1) = xd''(k) - xb3(k)
  dde.advance(-1.0, -251.0);
  EXPECT_EQ(dde.estimate(), 250.0);
  dde.reset();
  EXPECT_EQ(dde.estimate(), 0.0);
}

TEST(SlidingModeObserver, EstimatesTheRateOfARamp) {
  SlidingModeObserverParams p;
  p.beta = 50.0;  // above the ramp's rate so the observer can follow it
  SlidingModeObserver smo(p, kT);
  const double rate = 20.0;  // m/s^3
  double est = 0.0;
  for (int k = 0; k < 2000; ++k) est = smo.update(rate * k * kT);
  EXPECT_NEAR(est, rate, 0.05 * rate);
}

TEST(SlidingModeObserver, StaysFiniteAndNeverOvershootsAtAHugeStep) {
  SlidingModeObserverParams p;  // defaults: beta 1, c = 0.3, exponent capped
  SlidingModeObserver smo(p, kT);
  smo.update(0.0);
  double previous_gap = 1e4;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(std::isfinite(smo.update(1e4)));  // a 10^4 m/s^2 jump of xb3
    const double gap = 1e4 - smo.tracked();
    ASSERT_GE(gap, 0.0) << "w1 overshot xb3 at step " << k;
    ASSERT_LE(gap, previous_gap) << "the gap grew at step " << k;
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e4);  // it did move
  // After the capped injection has had time, the estimate decays back toward 0
  // once xb3 is constant again (the low-pass forgets the transient).
  double est = 0.0;
  for (int k = 0; k < 5000; ++k) est = smo.update(1e4);
  EXPECT_LT(std::abs(est), 1.0);
}

}  // namespace
}  // namespace ehs::control
