#pragma once
// Counts consecutive RUNNING samples without a fresh valid valve request and
// says what to do about them (MissPolicy in idl/ehs_supervisor.proto):
//   miss 1..N        kHoldLast: the last valid request is held
//   miss N+1..M-1    kSafe: the valve is in the safe state, the mode stays RUNNING
//   miss M and on    kEscalate: the mode goes to HOLD or FAULT
// with N = tolerated_misses, M = escalate_after_misses (M > N). A fresh valid
// request resets the count.

#include <cstdint>

#include "idl/ehs_supervisor.pb.h"

namespace ehs::supervisor {

enum class MissPhase : std::uint8_t { kFresh, kHoldLast, kSafe, kEscalate };

class MissMonitor {
 public:
  explicit MissMonitor(const config::MissPolicy& config)
      : tolerated_(config.tolerated_misses()), escalate_after_(config.escalate_after_misses()) {}

  // One RUNNING sample: fresh is true when a valid request arrived for it.
  MissPhase record(bool fresh) {
    if (fresh) {
      consecutive_ = 0;
      return MissPhase::kFresh;
    }
    ++consecutive_;
    if (consecutive_ <= tolerated_) return MissPhase::kHoldLast;
    if (consecutive_ < escalate_after_) return MissPhase::kSafe;
    return MissPhase::kEscalate;
  }

  void reset() { consecutive_ = 0; }
  std::uint32_t consecutive() const { return consecutive_; }

 private:
  std::uint32_t tolerated_;
  std::uint32_t escalate_after_;
  std::uint32_t consecutive_ = 0;
};

}  // namespace ehs::supervisor
