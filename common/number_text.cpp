#include "common/number_text.h"

#include <charconv>

namespace ehs {

// std::to_chars with a precision prints exactly what printf("%.17g") prints
// (the standard defines it so), without printf's arbitrary-precision digit
// loop: a quarter of the time (bench/core/number_text_bench.cpp), and the
// traces format a row per sample.
ExactNumber::ExactNumber(double v) {
  const std::to_chars_result r =
      std::to_chars(text_, text_ + sizeof text_ - 1, v, std::chars_format::general, kDigits);
  *r.ptr = '\0';
}

}  // namespace ehs
