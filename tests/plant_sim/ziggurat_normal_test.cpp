// ZigguratNormal: the layer tables and the distribution of its variates
// against N(0, 1) (moments, a fine-binned chi-square that sees every wedge,
// the tail beyond r, symmetry, independence of successive variates).

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "plant_sim/ziggurat_normal.h"

namespace ehs::plant {
namespace {

constexpr int kN = 4'000'000;

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

std::vector<double> variates(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  ZigguratNormal normal;
  std::vector<double> z(kN);
  for (double& v : z) v = normal(rng);
  return z;
}

TEST(ZigguratNormal, EveryLayerHasTheSameAreaAndTheTopCloses) {
  const auto& t = ZigguratNormal::tables();
  const auto f = [](double x) { return std::exp(-0.5 * x * x); };
  // Base layer: v = x[0] * f(r), and the rectangle part plus the tail.
  EXPECT_NEAR(t.x[0] * f(ZigguratNormal::kR), t.v, 1e-15);
  const double tail = std::sqrt(2.0 * std::acos(-1.0)) * (1.0 - normal_cdf(ZigguratNormal::kR));
  EXPECT_NEAR(ZigguratNormal::kR * f(ZigguratNormal::kR) + tail, t.v, 1e-15);
  EXPECT_EQ(t.x[1], ZigguratNormal::kR);
  for (int i = 1; i < ZigguratNormal::kLayers; ++i) {
    ASSERT_LT(t.x[i + 1], t.x[i]) << i;
    ASSERT_NEAR(t.x[i] * (t.f[i + 1] - t.f[i]), t.v, 1e-12 * t.v) << "layer " << i;
  }
  EXPECT_EQ(t.x[ZigguratNormal::kLayers], 0.0);
  EXPECT_EQ(t.f[ZigguratNormal::kLayers], 1.0);
  // 256 layers of area v cover the half-normal's area sqrt(pi/2) plus the wedges' excess.
  EXPECT_GT(ZigguratNormal::kLayers * t.v, std::sqrt(0.5 * std::acos(-1.0)));
  EXPECT_LT(ZigguratNormal::kLayers * t.v, 1.02 * std::sqrt(0.5 * std::acos(-1.0)));
}

TEST(ZigguratNormal, MomentsAreThoseOfTheStandardNormal) {
  const auto z = variates(11);
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double v : z) {
    const double v2 = v * v;
    m1 += v;
    m2 += v2;
    m3 += v2 * v;
    m4 += v2 * v2;
  }
  m1 /= kN;
  m2 /= kN;
  m3 /= kN;
  m4 /= kN;
  // Bounds: 5 standard errors (1/sqrt(n), sqrt(2/n), sqrt(15/n), sqrt(96/n)).
  const double n = kN;
  EXPECT_NEAR(m1, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(m4, 3.0, 5.0 * std::sqrt(96.0 / n));
}

// Bins of 0.05 over [-4.5, 4.5] (each layer's wedge spans several of them
// near the shoulders) and the two tails: a wrong wedge or tail shows up as a
// chi-square far above its 181 degrees of freedom.
TEST(ZigguratNormal, FineBinnedHistogramMatchesTheNormalCdf) {
  const auto z = variates(12);
  constexpr double kLo = -4.5;
  constexpr double kWidth = 0.05;
  constexpr int kBins = 180;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> count(kBins + 2, 0.0);
  for (double v : z) {
    const double b = std::floor((v - kLo) / kWidth);
    const int k = b < 0.0 ? 0 : b >= kBins ? kBins + 1 : static_cast<int>(b) + 1;
    count[static_cast<std::size_t>(k)] += 1.0;
  }
  double chi2 = 0.0;
  for (int k = 0; k <= kBins + 1; ++k) {
    const double lo = k == 0 ? -kInf : kLo + (k - 1) * kWidth;
    const double hi = k == kBins + 1 ? kInf : kLo + k * kWidth;
    const double expected = kN * (normal_cdf(hi) - normal_cdf(lo));
    const double d = count[static_cast<std::size_t>(k)] - expected;
    chi2 += d * d / expected;
  }
  const double dof = kBins + 1;
  EXPECT_LT(chi2, dof + 5.0 * std::sqrt(2.0 * dof)) << "chi2 " << chi2;
}

TEST(ZigguratNormal, TailBeyondRHasTheNormalWeightAndShape) {
  const auto z = variates(13);
  const double r = ZigguratNormal::kR;
  double beyond = 0.0, excess_sum = 0.0, max_abs = 0.0;
  for (double v : z) {
    const double a = std::fabs(v);
    max_abs = std::max(max_abs, a);
    if (a > r) {
      beyond += 1.0;
      excess_sum += a - r;
    }
  }
  const double p = 2.0 * (1.0 - normal_cdf(r));  // 2.58e-4
  const double expected = kN * p;                  // ~1030
  EXPECT_NEAR(beyond, expected, 5.0 * std::sqrt(expected));
  // E[|X| - r | |X| > r] = phi(r)/Q(r) - r = 0.2405 for r = 3.654; its
  // standard deviation is about 0.23, so 5 standard errors is ~0.036.
  const double phi = std::exp(-0.5 * r * r) / std::sqrt(2.0 * std::acos(-1.0));
  const double mean_excess = phi / (0.5 * p) - r;
  EXPECT_NEAR(excess_sum / beyond, mean_excess, 0.04);
  EXPECT_LT(max_abs, 7.0);
}

TEST(ZigguratNormal, SignsAreBalancedAndSuccessiveVariatesUncorrelated) {
  const auto z = variates(14);
  double negative = 0.0, lag1 = 0.0, lag1_abs = 0.0, abs_mean = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    negative += z[i] < 0.0 ? 1.0 : 0.0;
    abs_mean += std::fabs(z[i]);
    if (i > 0) {
      lag1 += z[i] * z[i - 1];
      lag1_abs += std::fabs(z[i]) * std::fabs(z[i - 1]);
    }
  }
  const double n = kN;
  EXPECT_NEAR(negative / n, 0.5, 5.0 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(lag1 / (n - 1), 0.0, 5.0 / std::sqrt(n));
  // Magnitudes too (a layer index shared between draws would correlate them):
  // cov(|X_i|, |X_i-1|) = 0; the product's variance is 1 - (2/pi)^2.
  abs_mean /= n;
  const double two_over_pi = 2.0 / std::acos(-1.0);
  EXPECT_NEAR(lag1_abs / (n - 1) - abs_mean * abs_mean, 0.0,
              5.0 * std::sqrt(1.0 - two_over_pi * two_over_pi) / std::sqrt(n));
}

// A generator that replays given words, to drive each branch on purpose.
struct Scripted {
  std::vector<std::uint64_t> words;
  std::size_t next = 0;
  std::uint64_t operator()() { return words.at(next++); }
};

constexpr double kTwo53 = 9007199254740992.0;

// The word choosing `layer`, `negative` and the magnitude u in [0, 1).
std::uint64_t draw(unsigned layer, bool negative, double u) {
  const auto m = static_cast<std::uint64_t>(u * kTwo53);
  return (m << 11) | (static_cast<std::uint64_t>(negative) << 8) | layer;
}
// The word a uniform(g) turns into u.
std::uint64_t uniform_word(double u) { return static_cast<std::uint64_t>(u * kTwo53) << 11; }
double as_uniform(std::uint64_t w) { return static_cast<double>(w >> 11) / kTwo53; }

TEST(ZigguratNormal, InsideALayerTheScaledMagnitudeIsReturnedWithItsSign) {
  const auto& t = ZigguratNormal::tables();
  ZigguratNormal normal;
  const unsigned layer = 100;
  const double u = 0.5 * t.x[layer + 1] / t.x[layer];
  Scripted g{{draw(layer, true, u), draw(layer, false, u)}};
  const double expected = static_cast<double>(draw(layer, false, u) >> 11) / kTwo53 * t.x[layer];
  EXPECT_EQ(normal(g), -expected);
  EXPECT_EQ(normal(g), expected);
  EXPECT_EQ(g.next, 2u);  // one word each
}

// In a wedge the point is accepted exactly when y < exp(-x^2/2); a rejected
// one starts over with the next word.
TEST(ZigguratNormal, AWedgePointIsAcceptedExactlyBelowTheDensity) {
  const auto& t = ZigguratNormal::tables();
  for (unsigned layer : {1u, 37u, 128u, 200u, 255u}) {
    const double u = 0.5 * (1.0 + t.x[layer + 1] / t.x[layer]);  // x in (x[i+1], x[i])
    const std::uint64_t w = draw(layer, false, u);
    const double x = static_cast<double>(w >> 11) / kTwo53 * t.x[layer];
    ASSERT_GT(x, t.x[layer + 1]);
    const double fx = std::exp(-0.5 * x * x);
    const double at = (fx - t.f[layer]) / (t.f[layer + 1] - t.f[layer]);  // y = f(x) at this uniform
    ASSERT_GT(at, 0.01);
    ASSERT_LT(at, 0.99);
    const std::uint64_t fallback = draw(3, true, 0.25);  // inside layer 3
    const double fallback_value = -as_uniform(fallback) * t.x[3];
    {
      ZigguratNormal normal;
      Scripted g{{w, uniform_word(at - 1e-3), fallback}};
      EXPECT_EQ(normal(g), x) << "layer " << layer;
      EXPECT_EQ(g.next, 2u);
    }
    {
      ZigguratNormal normal;
      Scripted g{{w, uniform_word(at + 1e-3), fallback}};
      EXPECT_EQ(normal(g), fallback_value) << "layer " << layer;
      EXPECT_EQ(g.next, 3u);
    }
  }
}

// The base layer beyond r draws from the tail by Marsaglia's method.
TEST(ZigguratNormal, TheBaseLayerBeyondRDrawsFromTheTail) {
  const auto& t = ZigguratNormal::tables();
  const double r = ZigguratNormal::kR;
  const double u = 0.5 * (1.0 + r / t.x[0]);  // x in (r, x[0])
  // First pair rejected (2y <= x^2), the second accepted, and only by the
  // criterion 2y > x^2 (it has y <= x^2).
  const std::uint64_t u1a = uniform_word(0.9), u2a = uniform_word(0.01);
  const std::uint64_t u1b = uniform_word(0.9), u2b = uniform_word(0.259);
  const double xa = -std::log(1.0 - as_uniform(u1a)) / r;
  const double ya = -std::log(1.0 - as_uniform(u2a));
  ASSERT_LE(ya + ya, xa * xa);
  const double xb = -std::log(1.0 - as_uniform(u1b)) / r;
  const double yb = -std::log(1.0 - as_uniform(u2b));
  ASSERT_GT(yb + yb, xb * xb);
  ASSERT_LE(yb, xb * xb);
  ZigguratNormal normal;
  Scripted g{{draw(0, true, u), u1a, u2a, u1b, u2b}};
  EXPECT_EQ(normal(g), -(r + xb));
  EXPECT_EQ(g.next, 5u);
}

TEST(ZigguratNormal, SameGeneratorStateGivesTheSameVariates) {
  std::mt19937_64 a(99), b(99);
  ZigguratNormal na, nb;
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(na(a), nb(b)) << i;
}

}  // namespace
}  // namespace ehs::plant
