// ExactNumber (common/number_text.h): the text traces, exports and metric
// files compare runs through. It must be printf's "%.17g" to the letter (the
// files written before keep comparing equal) and read back to the same bits.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "common/number_text.h"

namespace ehs {
namespace {

std::string printf_17g(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

TEST(ExactNumber, IsPrintfsPercent17gToTheLetterAndReadsBackToTheSameBits) {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) {
    double v = 0.0;
    if (i % 3 == 0) {
      const std::uint64_t bits = rng();  // any bit pattern: subnormals, NaNs, huge
      std::memcpy(&v, &bits, sizeof v);
    } else {
      v = std::ldexp(unit(rng), static_cast<int>(rng() % 80) - 40);  // a rig's magnitudes
    }
    const ExactNumber n(v);
    ASSERT_EQ(std::string(n.c_str()), printf_17g(v)) << i;
    if (std::isnan(v)) continue;
    const double back = std::strtod(n.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << n.c_str();
  }
}

TEST(ExactNumber, TheSpecialValuesAndTheLongestText) {
  const double lowest = std::numeric_limits<double>::denorm_min();
  for (double v : {0.0, -0.0, 1.0, -1.2345678901234567e-308, lowest,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN(),
                   -std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_EQ(exact_number(v), printf_17g(v));
  }
  EXPECT_EQ(exact_number(-1.2345678901234567e-308), "-1.2345678901234567e-308");
  EXPECT_EQ(exact_number(0.1), "0.10000000000000001");
}

}  // namespace
}  // namespace ehs
