#pragma once
// Latency percentiles without allocation in the loop: a fixed log-linear
// histogram (1 us bins up to 1 ms, 10 us up to 10 ms, 100 us up to 100 ms,
// one overflow bin) plus the exact maximum. A percentile is reported as the
// upper edge of its bin, so it is never optimistic by more than one bin.

#include <array>
#include <cstdint>

namespace ehs::services {

class LatencyHistogram {
 public:
  // Negative latencies (clock skew between hosts) count in the first bin.
  void add(std::int64_t latency_ns);

  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  // q in [0, 1]; 0 when empty. Above 100 ms it returns the exact maximum.
  std::int64_t percentile_ns(double q) const;

 private:
  static constexpr int kBinsPerDecade = 900;   // 100..999 steps of the decade's unit
  static constexpr int kFirstBins = 1000;      // 0..999 us at 1 us
  static constexpr int kDecades = 2;           // then 10 us and 100 us steps
  static constexpr int kBins = kFirstBins + kDecades * kBinsPerDecade + 1;

  static int bin_of(std::int64_t ns);
  static std::int64_t upper_edge_ns(int bin);

  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace ehs::services
