#pragma once
// The text of a double that reads back to the same bits ("%.17g"): traces,
// CSV exports and metric files compare runs bit for bit through it.

#include <string>

namespace ehs {

// The text in a fixed buffer, for per-sample rows that must not allocate.
class ExactNumber {
 public:
  // Significant digits that make every double read back to its own bits.
  static constexpr int kDigits = 17;

  explicit ExactNumber(double v);
  const char* c_str() const { return text_; }

 private:
  char text_[32];  // "%.17g" needs at most 24 ("-1.2345678901234567e-308")
};

inline std::string exact_number(double v) { return ExactNumber(v).c_str(); }

}  // namespace ehs
