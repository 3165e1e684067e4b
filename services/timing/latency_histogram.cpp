#include "services/timing/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace ehs::services {
namespace {
constexpr std::int64_t kUs = 1000;
}

int LatencyHistogram::bin_of(std::int64_t ns) {
  if (ns < 0) return 0;
  const std::int64_t us = ns / kUs;
  if (us < kFirstBins) return static_cast<int>(us);
  std::int64_t unit = 10;
  int base = kFirstBins;
  for (int d = 0; d < kDecades; ++d, unit *= 10, base += kBinsPerDecade) {
    // Decade d covers [1000*10^d, 10000*10^d) us in steps of `unit` us.
    const std::int64_t step = us / unit;  // 100..999 inside the decade
    if (step < 1000) return base + static_cast<int>(step - 100);
  }
  return kBins - 1;
}

std::int64_t LatencyHistogram::upper_edge_ns(int bin) {
  if (bin < kFirstBins) return (bin + 1) * kUs;
  std::int64_t unit = 10;
  int base = kFirstBins;
  for (int d = 0; d < kDecades; ++d, unit *= 10, base += kBinsPerDecade) {
    if (bin < base + kBinsPerDecade) return (bin - base + 100 + 1) * unit * kUs;
  }
  return -1;  // overflow bin: no edge
}

void LatencyHistogram::add(std::int64_t latency_ns) {
  ++bins_[static_cast<std::size_t>(bin_of(latency_ns))];
  ++count_;
  max_ns_ = std::max(max_ns_, latency_ns);
}

std::int64_t LatencyHistogram::percentile_ns(double q) const {
  if (count_ == 0) return 0;
  const double clamped = std::clamp(q, 0.0, 1.0);
  // Rank of the sample at quantile q (1-based), at least the first.
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) {
      const std::int64_t edge = upper_edge_ns(b);
      return edge < 0 ? max_ns_ : std::min(edge, max_ns_);
    }
  }
  return max_ns_;
}

}  // namespace ehs::services
