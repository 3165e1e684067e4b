#pragma once
// Classifies every received loop sample by its sequence number and its age.
//
// The age is receive time minus the time the plant published the sensor sample
// the message answers (SampleStamp.origin_time_ns), so every hop judges the
// same end-to-end budget:
//   age <= late          on time
//   late < age <= too    late      (still used)
//   age > too            too late  (the plant has moved on; the supervisor and
//                                   the plant drop it)
// A jump in seq counts the skipped numbers as lost; a repeat of the newest seq
// is a duplicate (lockstep re-send); an older seq is stale: counted too late
// and no longer lost, and never processed (it would rewind a filter or a law).
// Pure: times are arguments.

#include <cstdint>

namespace ehs::services {

struct TimingThresholds {
  std::int64_t late_ns = 0;
  std::int64_t too_late_ns = 0;
  // Lockstep: the loop waits for each sample, so age is no verdict.
  bool ages_judged = true;
};

// kOutOfSequence: rejected by the sequence guard before any verdict
// (sequence_guard.h: a jump beyond the window, a stamp far from the plant
// time); never counted here, never the newest. The classifier never returns it.
enum class Arrival { kOnTime, kLate, kTooLate, kDuplicate, kStale, kOutOfSequence };

struct ArrivalCounts {
  std::uint64_t received = 0;
  std::uint64_t on_time = 0;
  std::uint64_t late = 0;
  std::uint64_t too_late = 0;
  std::uint64_t lost = 0;
  std::uint64_t duplicate = 0;
};

class TimingClassifier {
 public:
  // Throws std::invalid_argument unless 0 < late <= too_late (when judged).
  explicit TimingClassifier(TimingThresholds thresholds);

  Arrival classify(std::uint64_t seq, std::int64_t origin_ns, std::int64_t receive_ns);

  // A new incarnation of the writer (seq from 0 again): the next sample is
  // the first, as after start-up; the counts stay.
  void restart() { any_ = false; newest_ = 0; }

  // The age verdict alone (on time, late or too late), without counting.
  Arrival judge_age(std::int64_t age_ns) const;

  const ArrivalCounts& counts() const { return counts_; }
  // Newest sequence number seen (valid once counts().received > 0).
  std::uint64_t newest_seq() const { return newest_; }

 private:
  TimingThresholds thresholds_;
  ArrivalCounts counts_;
  bool any_ = false;
  std::uint64_t newest_ = 0;
};

const char* to_string(Arrival a);

}  // namespace ehs::services
