#include "services/timing/run_epoch.h"

namespace ehs::services {

RunVerdict RunEpoch::check(std::uint64_t run_id, std::uint64_t seq) {
  if (!run_) {
    run_ = run_id;
    return RunVerdict::kSameRun;
  }
  if (run_id == *run_) return RunVerdict::kSameRun;
  if (!pinned_ && seq <= fresh_start_seq_) {
    run_ = run_id;
    ++new_runs_;
    return RunVerdict::kNewRun;
  }
  ++other_run_;
  return RunVerdict::kOtherRun;
}

void RunEpoch::pin(std::uint64_t run_id) {
  run_ = run_id;
  pinned_ = true;
}

std::uint64_t plant_run_id(std::int64_t start_ns) {
  return start_ns > 0 ? static_cast<std::uint64_t>(start_ns) : 1;
}

}  // namespace ehs::services
