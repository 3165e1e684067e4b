#pragma once
// Which run of the plant a paired writer's samples belong to (issue 11,
// finding 3). Every loop stamp carries the run id ehs-plant drew at its start
// (idl/ehs_topics.idl SampleStamp.run_id), copied hop by hop. A restarted
// plant is a new incarnation: a new writer (GUID) of the same participant
// name, and a new run id, with its sequence from 0 again. Writer pairing
// (writer_pairing.h) lets it pair only once the old writer is gone; this says
// when a sample of the paired writer starts a new run:
//
//   first sample heard          its run is the run (no restart: the start)
//   same run id                 kSameRun
//   another run id, seq <= fresh_start_seq
//                               kNewRun: the caller restarts its sequence
//                               tracking and its per-run state
//   another run id, later seq   kOtherRun: rejected and counted (a sample
//                               of no run this consumer follows)
//
// A new run starts at seq 0 (and sample 0 is re-sent until the loop answers
// it), so its first sample heard lies within fresh_start_seq of 0 (the
// sequence window). A consumer bound to one run (the plant: a command must
// answer one of its own samples) is pinned: every other run id is kOtherRun.
// Pure; not thread-safe (the owning node serialises calls).

#include <cstdint>
#include <optional>

namespace ehs::services {

enum class RunVerdict { kSameRun, kNewRun, kOtherRun };

class RunEpoch {
 public:
  explicit RunEpoch(std::uint64_t fresh_start_seq) : fresh_start_seq_(fresh_start_seq) {}

  RunVerdict check(std::uint64_t run_id, std::uint64_t seq);
  // Only samples of this run are accepted from now on.
  void pin(std::uint64_t run_id);

  const std::optional<std::uint64_t>& run() const { return run_; }
  std::uint32_t new_runs() const { return new_runs_; }
  std::uint64_t other_run_samples() const { return other_run_; }

 private:
  std::uint64_t fresh_start_seq_;
  std::optional<std::uint64_t> run_;
  bool pinned_ = false;
  std::uint32_t new_runs_ = 0;
  std::uint64_t other_run_ = 0;
};

// The run id of a plant started at wall time start_ns (ns since the Unix
// epoch): that time itself. Unique per incarnation, since a restarted plant
// starts after its predecessor died, never in the same nanosecond; it tells a
// person reading a recording when that plant run began; and it is nonzero (0
// is "no run named"), so it is 1 for a clock at or before the epoch.
std::uint64_t plant_run_id(std::int64_t start_ns);

}  // namespace ehs::services
