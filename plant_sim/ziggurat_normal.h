#pragma once
// Standard normal variates by the ziggurat method (G. Marsaglia, W. W. Tsang,
// "The Ziggurat Method for Generating Random Variables", J. Stat. Softw. 5(8),
// 2000), 256 layers of equal area under f(x) = exp(-x^2/2), x >= 0.
//
// The sensor model's noise source: about 99 % of the variates cost one 64-bit
// draw and one table lookup, against a log, a sqrt and ~1.3 draws per variate
// for the polar method of std::normal_distribution. The method is exact, not
// an approximation: a point falling in a layer's wedge is accepted against
// exp(-x^2/2) and the base layer's tail beyond r by Marsaglia's tail method, so
// the variates follow N(0, 1) to the resolution of the 53-bit uniforms.
//
// Each draw supplies the layer index (bits 0-7), the sign (bit 8) and the
// 53-bit magnitude (bits 11-63): disjoint bits, so the correlation between
// layer and value of the original 32-bit version does not arise.

#include <cmath>
#include <cstdint>

namespace ehs::plant {

class ZigguratNormal {
 public:
  static constexpr int kLayers = 256;
  // Right edge of the base layer's rectangle (Marsaglia & Tsang, 256 layers).
  static constexpr double kR = 3.6541528853610088;

  // x[i]: width of layer i, decreasing from x[0] (the base layer's width
  // including its tail, v / f(r)) over x[1] = r to x[256] = 0. f[i] = f(x[i]).
  struct Tables {
    double v = 0.0;  // area of every layer
    double x[kLayers + 1] = {};
    double f[kLayers + 1] = {};
  };
  static const Tables& tables();

  ZigguratNormal() : t_(&tables()) {}

  // One N(0, 1) variate from the 64-bit generator g (e.g. std::mt19937_64).
  template <class Generator64>
  double operator()(Generator64& g) {
    for (;;) {
      const std::uint64_t bits = g();
      const auto i = static_cast<unsigned>(bits & kLayerMask);
      // +1 or -1 exactly, from the sign bit. A multiplication, not a branch:
      // the bit is random, so a branch on it mispredicts every other variate.
      const double sign = 1.0 - 2.0 * static_cast<double>((bits >> kSignBit) & 1u);
      const double x = static_cast<double>(bits >> kMagnitudeShift) * kTwoPowMinus53 * t_->x[i];
      // Inside the part of layer i that lies wholly under f: the common case.
      if (x < t_->x[i + 1]) return sign * x;
      if (i == 0) return sign * tail_beyond_r(g);
      // The wedge between x[i+1] and x[i]: accept against f itself.
      const double y = t_->f[i] + uniform(g) * (t_->f[i + 1] - t_->f[i]);
      if (y < std::exp(-0.5 * x * x)) return sign * x;
    }
  }

 private:
  // Bits of a draw: layer index (0-7), sign (8), 53-bit magnitude (11-63).
  static constexpr std::uint64_t kLayerMask = kLayers - 1;
  static constexpr int kSignBit = 8;
  static constexpr int kMagnitudeShift = 11;
  static constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;

  // Uniform on [0, 1) with 53 random bits.
  template <class Generator64>
  static double uniform(Generator64& g) {
    return static_cast<double>(g() >> kMagnitudeShift) * kTwoPowMinus53;
  }

  // Marsaglia's tail method: r + x with x exponential(r), accepted with
  // probability exp(-x^2/2), gives the normal density beyond r.
  template <class Generator64>
  static double tail_beyond_r(Generator64& g) {
    for (;;) {
      // 1 - U lies in (0, 1], so the logarithms are finite.
      const double x = -std::log(1.0 - uniform(g)) / kR;
      const double y = -std::log(1.0 - uniform(g));
      if (y + y > x * x) return kR + x;
    }
  }

  const Tables* t_;
};

}  // namespace ehs::plant
