// NARC and DRC in isolation: the error coordinates of steps 1-3, DRC keeps its
// nominal estimates, NARC adapts inside the box, the robust gain stays a small
// share of eta3 with the stable gains and explodes with the paper's norms.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "controller/adaptive_robust_controller.h"
#include "controller/robust_gain.h"

namespace ehs::control {
namespace {

constexpr double kT = 1e-3;
constexpr double kLimit = 10.0;
using Arc = AdaptiveRobustController;

config::RobustGains narc_gains() {
  config::RobustGains g;  // schema defaults = the stable set
  g.mutable_gamma_h1()->set_c0(2.87e-9);
  g.mutable_gamma_h1()->set_c1(2.87e-9);
  g.mutable_gamma_h1()->set_c2(4.28e-8);
  return g;
}

FilteredState balanced_state(double x1, double x2) {
  // Pressures with zero net force, as at rest (model doc "Conventions").
  const auto c = ModelCoefficients::from(config::PlantParams());
  FilteredState f;
  f.x1 = x1;
  f.x2 = x2;
  f.p2 = c.supply_pa / (c.area_ratio + 1.0 / (c.area_ratio * c.area_ratio));
  f.p1 = c.area_ratio * f.p2;
  return f;
}

TEST(AdaptiveRobustController, ErrorCoordinatesFollowStepsOneAndTwo) {
  const config::RobustGains g = narc_gains();
  Arc narc(Arc::Variant::kNarc, g, config::PlantParams(), kLimit, kT);
  ReferenceSample r;
  r.xd = 0.002;
  r.xd1 = 0.01;
  r.xd2 = 0.3;
  const FilteredState x = balanced_state(0.0015, 0.012);
  const auto out = narc.update(x, r, kT);
  const double k1 = g.k1();
  const double k2 = g.h1() * g.h1() / (4 * g.delta()) + g.eta2();
  const double z1 = x.x1 - r.xd;
  const double z2 = (x.x2 - r.xd1) + k1 * z1;
  const double xb3 = ModelCoefficients::from(config::PlantParams()).xb3(x.p1, x.p2);
  const double xb3d = r.xd2 - z1 - k1 * (x.x2 - r.xd1) - k2 * z2 - 0.0;  // dhat(0) = 0
  EXPECT_DOUBLE_EQ(out.telemetry.z1, z1);
  EXPECT_DOUBLE_EQ(out.telemetry.z2, z2);
  EXPECT_NEAR(out.telemetry.z3, xb3 - xb3d, 1e-9 * std::abs(xb3d));
  EXPECT_EQ(out.telemetry.dhat, 0.0);
  // The next sample's disturbance estimate is xd''(k) - xb3(k).
  const auto next = narc.update(x, r, kT);
  EXPECT_NEAR(next.telemetry.dhat, r.xd2 - xb3, 1e-12);
}

TEST(AdaptiveRobustController, PositiveErrorGivesRetractingCurrent) {
  Arc drc(Arc::Variant::kDrc, narc_gains(), config::PlantParams(), kLimit, kT);
  ReferenceSample r;  // hold at 0
  const auto out = drc.update(balanced_state(0.001, 0.0), r, kT);
  EXPECT_LT(out.u_ma, 0.0);
  const auto out2 = Arc(Arc::Variant::kDrc, narc_gains(), config::PlantParams(), kLimit, kT)
                        .update(balanced_state(-0.001, 0.0), r, kT);
  EXPECT_GT(out2.u_ma, 0.0);
}

TEST(AdaptiveRobustController, DrcKeepsNominalEstimatesNarcAdaptsInsideTheBox) {
  Arc drc(Arc::Variant::kDrc, narc_gains(), config::PlantParams(), kLimit, kT);
  Arc narc(Arc::Variant::kNarc, narc_gains(), config::PlantParams(), kLimit, kT);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  ControlOutput d, a;
  bool moved = false;
  for (int k = 0; k < 20000; ++k) {
    ReferenceSample r;
    r.xd = 0.05 * std::sin(0.2 * M_PI * k * kT);
    FilteredState x = balanced_state(r.xd + 1e-4 * n(rng), 0.01 * n(rng));
    x.p1 += 2e5 * n(rng);
    d = drc.update(x, r, kT);
    a = narc.update(x, r, kT);
    const auto& box = narc.boxes().h1;
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(a.telemetry.theta[3 + i], box.lower[i]);
      ASSERT_LE(a.telemetry.theta[3 + i], box.upper[i]);
      if (a.telemetry.theta[3 + i] != narc.nominal().ah1[i]) moved = true;
    }
  }
  for (int i = 0; i < 9; ++i) {
    const double nominal = i < 3 ? drc.nominal().ag[i]
                                 : (i < 6 ? drc.nominal().ah1[i - 3] : drc.nominal().ah2[i - 6]);
    EXPECT_EQ(d.telemetry.theta[i], nominal) << "DRC estimate " << i << " moved";
  }
  EXPECT_TRUE(moved) << "NARC never adapted ah1";
}

TEST(AdaptiveRobustController, OutputIsWithinTheLimitAndFiniteForWildInputs) {
  Arc narc(Arc::Variant::kNarc, narc_gains(), config::PlantParams(), kLimit, kT);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-0.3, 0.3), vel(-2, 2), p(-1e6, 12e6);
  for (int k = 0; k < 20000; ++k) {
    FilteredState x;
    x.x1 = pos(rng);
    x.x2 = vel(rng);
    x.p1 = p(rng);
    x.p2 = p(rng);
    ReferenceSample r;
    r.xd = pos(rng);
    const auto out = narc.update(x, r, kT);
    ASSERT_TRUE(std::isfinite(out.u_ma));
    ASSERT_LE(std::abs(out.u_ma), kLimit);
  }
}

TEST(RobustGain, ComponentWiseBoundIsSmallEuclideanIsHuge) {
  const config::RobustGains g = narc_gains();
  const auto c = ModelCoefficients::from(config::PlantParams());
  ParameterBoxes boxes{ParameterBox::around(c.ag, 0.2), ParameterBox::around(c.ah1, 0.2),
                       ParameterBox::around(c.ah2, 0.2)};
  RobustGainParams p;
  p.eta3 = g.eta3();
  p.eps_g = g.eps_g();
  p.eps_h1 = g.eps_h1();
  p.eps_h2 = g.eps_h2();
  p.eps_d = g.eps_d();
  p.eps_e = g.eps_e();
  p.k1_plus_k2 = g.k1() + g.h1() * g.h1() / (4 * g.delta()) + g.eta2();
  p.h1 = g.h1();
  p.h2 = g.h2();
  const Regressors r = regressors(c, 0.03, 0.03, 2.6e6, 3.6e6, true);
  const Vec3 phi = {1e-7, 1e-9, 1e-12};
  const double k3 = robust_gain(p, boxes, r, phi, 2.0);
  EXPECT_GT(k3, p.eta3);
  EXPECT_LT(k3 - p.eta3, 0.05 * p.eta3) << "h must stay a small share of eta3";
  p.euclidean = true;
  const double k3_euclid = robust_gain(p, boxes, r, phi, 2.0);
  EXPECT_GT(k3_euclid, 1e3 * k3) << "the paper's mixed-unit norms inflate h";
}

TEST(AdaptiveRobustController, TakeOverKeepsOrResetsEstimates) {
  Arc narc(Arc::Variant::kNarc, narc_gains(), config::PlantParams(), kLimit, kT);
  ReferenceSample r;
  for (int k = 0; k < 2000; ++k) {
    r.xd = 0.05 * std::sin(0.2 * M_PI * k * kT);
    FilteredState x = balanced_state(r.xd + 1e-4, 0.0);
    narc.update(x, r, kT);
  }
  const FilteredState x = balanced_state(r.xd, 0.0);
  const auto before = narc.update(x, r, kT).telemetry.theta;
  narc.take_over(x, r, 1.0);
  const auto kept = narc.update(x, r, kT).telemetry.theta;
  EXPECT_NEAR(kept[3], before[3], 1e-3 * std::abs(before[3]));
  narc.reset();
  narc.take_over(x, r, 1.0);
  narc.update(x, r, kT);
  EXPECT_NEAR(narc.update(x, r, kT).telemetry.theta[3], narc.nominal().ah1[0],
              1e-3 * narc.nominal().ah1[0]);
}

}  // namespace
}  // namespace ehs::control
