// Projection keeps every estimate inside [a_min, a_max] for any input sequence
// (model doc section 5), and lets an estimate move freely inside the box.

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "controller/parameter_projection.h"

namespace ehs::control {
namespace {

TEST(ParameterProjection, EstimatesStayInTheBoxUnderRandomInput) {
  const Vec3 nominal = {1.156e-6, -2.3e-8, 1.0};
  const ParameterBox box = ParameterBox::around(nominal, 0.2);
  std::mt19937_64 rng(11);
  std::cauchy_distribution<double> wild(0.0, 1e3);  // heavy tails: huge steps happen
  Vec3 theta = nominal;
  for (int k = 0; k < 200000; ++k) {
    const Vec3 tau = {wild(rng), wild(rng), wild(rng)};
    const Vec3 gamma = {1e-6, 1e-3, 1.0};
    projected_step(theta, gamma, tau, 1e-3, box);
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(theta[i], box.lower[i]) << "step " << k << " component " << i;
      ASSERT_LE(theta[i], box.upper[i]) << "step " << k << " component " << i;
    }
  }
}

TEST(ParameterProjection, NanUpdateIsIgnored) {
  const ParameterBox box = ParameterBox::around({1.0, 2.0, 3.0}, 0.2);
  Vec3 theta = {1.0, 2.0, 3.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  projected_step(theta, {1, 1, 1}, {nan, nan, nan}, 1e-3, box);
  EXPECT_EQ(theta[0], 1.0);
  EXPECT_EQ(theta[1], 2.0);
  EXPECT_EQ(theta[2], 3.0);
}

TEST(ParameterProjection, MovesInsideAndStopsAtTheBound) {
  const ParameterBox box = ParameterBox::around({1.0, -1.0, 0.0}, 0.2);
  EXPECT_DOUBLE_EQ(box.lower[1], -1.2);  // sign-aware for negative nominals
  EXPECT_DOUBLE_EQ(box.upper[1], -0.8);
  Vec3 theta = {1.0, -1.0, 0.0};
  projected_step(theta, {1, 1, 1}, {10.0, -10.0, 10.0}, 1e-3, box);
  EXPECT_DOUBLE_EQ(theta[0], 1.01);
  EXPECT_DOUBLE_EQ(theta[1], -1.01);
  EXPECT_DOUBLE_EQ(theta[2], 0.0);  // a zero nominal has a zero-width box
  for (int k = 0; k < 100; ++k) projected_step(theta, {1, 1, 1}, {10.0, -10.0, 0.0}, 1e-3, box);
  EXPECT_DOUBLE_EQ(theta[0], 1.2);
  EXPECT_DOUBLE_EQ(theta[1], -1.2);
  // Leaving the bound inward is allowed at once.
  projected_step(theta, {1, 1, 1}, {-10.0, 10.0, 0.0}, 1e-3, box);
  EXPECT_LT(theta[0], 1.2);
  EXPECT_GT(theta[1], -1.2);
}

}  // namespace
}  // namespace ehs::control
