#include "common/number_text.h"

#include <cstdio>

namespace ehs {

ExactNumber::ExactNumber(double v) { std::snprintf(text_, sizeof text_, "%.17g", v); }

}  // namespace ehs
