#pragma once
// Table 1 of Feng & Yan 2020 (M / mu in mm, phi in degrees), printed beside
// our results for comparison. Reference data, not tuning values.

#include <array>
#include <string_view>

namespace ehs::sim {

struct PaperMetrics {
  std::string_view law;
  int condition;  // 1 nominal, 2 sudden load, 3 variation + load
  double max_error_mm, mean_error_mm, phase_lag_deg;
};

inline constexpr std::array<PaperMetrics, 9> kPaperTable1 = {{
    {"pid", 1, 4.7, 3.2, 5.4},     {"pid", 2, 4.9, 3.2, 5.9},     {"pid", 3, 4.8, 3.2, 6.1},
    {"drc", 1, 2.7, 0.27, 0.07},   {"drc", 2, 2.4, 0.275, 0.0757}, {"drc", 3, 3.2, 0.28, 0.085},
    {"narc", 1, 1.8, 0.25, 0.06},  {"narc", 2, 2.4, 0.263, 0.061}, {"narc", 3, 5.6, 0.126, 0.055},
}};

inline const PaperMetrics* paper_metrics(std::string_view law, int condition) {
  for (const auto& p : kPaperTable1) {
    if (p.law == law && p.condition == condition) return &p;
  }
  return nullptr;
}

}  // namespace ehs::sim
