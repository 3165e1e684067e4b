#pragma once
// Sequence sanity of one paired writer on a loop topic (issue 11, finding 2).
// Writer pairing (writer_pairing.h) says who may write; this says whether
// what the paired writer sent can be a sample of this run at all. A sample
// (seq k, plant time t) is rejected, counted and never becomes the newest when
//
//   jump:      k > newest + 1 + window_ahead + floor((receive - newest_receive) / T_wall)
//              (T_wall: the real-time period; lockstep has none, the term is 0),
//              or k >= samples (the run has samples 0 .. samples-1);
//   stamp off: |t - k T| > stamp_tolerance_s (every loop stamp carries
//              t_k = k T, idl/ehs_topics.idl SampleStamp).
//
// So one seq = 2^62 from a buggy or hostile producer is one rejected sample,
// not a new "newest" that turns every later sample stale (the rig wedged:
// issue 11, finding 2). A real-time producer that skipped samples after an
// overrun stays inside the bound, because the wall clock advanced with it.
//
// Re-anchoring: the guard must not wedge the loop the other way. A consumer
// that was out of the loop for a while (descheduled on a loaded host while a
// supervisor answered alone, a KEEP_LAST 1 reader that lost samples) sees the
// writer's sequence far ahead of its newest. When resync_samples jumps in a
// row form one increasing sequence (each within the window of the one
// before), that sequence is the writer's: the last of them is accepted and
// becomes the newest. A lone wild number has no such successors (the true
// samples that follow are below it) and stays rejected.
// A new incarnation of the writer (restarted, seq from 0 again) is the
// caller's to recognise (its identity, the stamp's run id) and restart().
// Pure: times are arguments; not thread-safe (the owning node serialises).

#include <cstdint>
#include <limits>
#include <optional>

namespace ehs::services {

struct SequenceWindow {
  // Samples beyond the next expected one still accepted. The default is no
  // bound (unit tests of other parts, benchmarks); the services take theirs
  // from the rig config (RigTiming.sequence_window).
  std::uint64_t ahead = std::numeric_limits<std::uint64_t>::max();
  std::int64_t wall_period_ns = 0;  // real time: T in ns; 0: lockstep (no wall-clock allowance)
  double sample_time_s = 0.0;       // T; 0: stamps not judged
  double stamp_tolerance_s = 0.0;   // |t - k T| accepted
  std::uint64_t samples = 0;        // samples in the run; 0: unknown
  std::uint32_t resync_samples = 0;  // coherent jumps that re-anchor; 0: never
};

enum class SequenceVerdict { kAccepted, kJump, kStampOff };

class SequenceGuard {
 public:
  explicit SequenceGuard(SequenceWindow window = {});

  // The verdict for sample (seq, sample_time_s) received at receive_ns. An
  // accepted seq above the newest becomes the newest; a rejected one is counted.
  SequenceVerdict check(std::uint64_t seq, double sample_time_s, std::int64_t receive_ns);
  // A new incarnation of the writer: the next sample starts a sequence afresh.
  void restart();

  std::uint64_t jumps() const { return jumps_; }
  std::uint64_t stamps_off() const { return stamps_off_; }
  std::uint64_t rejected() const { return jumps_ + stamps_off_; }
  std::uint32_t restarts() const { return restarts_; }
  std::uint32_t resyncs() const { return resyncs_; }
  const SequenceWindow& window() const { return window_; }

 private:
  bool beyond_window(std::uint64_t seq, std::int64_t receive_ns) const;

  SequenceWindow window_;
  bool any_ = false;
  std::uint64_t newest_ = 0;
  std::int64_t newest_receive_ns_ = 0;
  std::uint64_t jumps_ = 0;
  std::uint64_t stamps_off_ = 0;
  std::uint32_t restarts_ = 0;
  std::uint32_t resyncs_ = 0;
  std::optional<std::uint64_t> last_jump_;  // the newest rejected jump
  std::uint32_t coherent_jumps_ = 0;        // jumps in a row, each within the window of the last
};

const char* to_string(SequenceVerdict v);

}  // namespace ehs::services
