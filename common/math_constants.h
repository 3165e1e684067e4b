#pragma once
// Numeric constants written once (C++17 has no std::numbers).

namespace ehs {

inline constexpr double kPi = 3.141592653589793238462643383280;
// Exactly 2 * kPi in binary floating point (doubling is exact).
inline constexpr double kTwoPi = 2.0 * kPi;

}  // namespace ehs
