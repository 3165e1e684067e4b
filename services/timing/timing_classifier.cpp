#include "services/timing/timing_classifier.h"

#include <stdexcept>

namespace ehs::services {

TimingClassifier::TimingClassifier(TimingThresholds thresholds) : thresholds_(thresholds) {
  if (thresholds_.ages_judged &&
      (thresholds_.late_ns <= 0 || thresholds_.too_late_ns < thresholds_.late_ns)) {
    throw std::invalid_argument("timing thresholds need 0 < late <= too_late, got late " +
                                std::to_string(thresholds_.late_ns) + " ns, too late " +
                                std::to_string(thresholds_.too_late_ns) + " ns");
  }
}

Arrival TimingClassifier::judge_age(std::int64_t age_ns) const {
  if (!thresholds_.ages_judged || age_ns <= thresholds_.late_ns) return Arrival::kOnTime;
  if (age_ns <= thresholds_.too_late_ns) return Arrival::kLate;
  return Arrival::kTooLate;
}

Arrival TimingClassifier::classify(std::uint64_t seq, std::int64_t origin_ns,
                                   std::int64_t receive_ns) {
  ++counts_.received;
  Arrival verdict;
  if (any_ && seq == newest_) {
    verdict = Arrival::kDuplicate;
  } else if (any_ && seq < newest_) {
    // Counted lost when the newer one came; it did arrive after all, uselessly.
    if (counts_.lost > 0) --counts_.lost;
    verdict = Arrival::kStale;
  } else {
    // The first sample after start-up is no gap: a late joiner starts anywhere.
    if (any_) counts_.lost += seq - newest_ - 1;
    newest_ = seq;
    any_ = true;
    verdict = judge_age(receive_ns - origin_ns);
  }
  switch (verdict) {
    case Arrival::kOnTime: ++counts_.on_time; break;
    case Arrival::kLate: ++counts_.late; break;
    case Arrival::kTooLate:
    case Arrival::kStale: ++counts_.too_late; break;
    case Arrival::kDuplicate: ++counts_.duplicate; break;
    case Arrival::kOutOfSequence: break;
  }
  return verdict;
}

const char* to_string(Arrival a) {
  switch (a) {
    case Arrival::kOnTime: return "on time";
    case Arrival::kLate: return "late";
    case Arrival::kTooLate: return "too late";
    case Arrival::kDuplicate: return "duplicate";
    case Arrival::kStale: return "stale";
    case Arrival::kOutOfSequence: return "out of sequence";
  }
  return "?";
}

}  // namespace ehs::services
