#pragma once
// The rig supervisor's loop watchdog on its own (wall) clock: is the plant or
// the filter still there? A dead producer sends nothing, so a check made only
// when a sample arrives never fires, and a dead plant's time stands still, so
// a timeout on plant time never fires either (issue 11, finding 3).
//
//   plant lost:  the plant owes the next sensor sample and sent none (no new
//                sample, no re-send) for plant_lost_ns. It owes one in real
//                time once the supervisor answered any sample (the plant
//                then ticks every period), in lockstep once the newest
//                sample was answered, and while it is pending a re-send every
//                resend interval (plant_node.h; the controller's stall is the
//                stall watchdog's business, a plant that stops re-sending is
//                lost: pending_lost_ns). Nothing is owed after the run's last
//                sample (real time: within plant_lost_ns of it, since a plant
//                that overran at the end skips its last samples unpublished).
//   filter lost: a sensor sample the supervisor received (new, or a lockstep
//                re-send, which a live filter answers again) has had no filtered
//                state of its seq or later for filter_lost_ns, and the plant
//                sent again since (the next sample, or a re-send): the filter
//                had a second chance. A plant killed between its sends reaches
//                the supervisor but not the filter (seen over UDP), and it is
//                the one lost. Judged only once the filter has been heard (its
//                start-up is the start-up timeout's business).
// A verdict needs two polls at least one period apart past the bound, so a
// supervisor that was itself descheduled (its readers' samples still queued)
// does not blame the plant. It clears when the producer is heard again.
// Pure: time is an argument.

#include <cstdint>
#include <optional>
#include <string>

namespace ehs::supervisor {

struct LoopWatchdogSettings {
  bool lockstep = true;
  std::int64_t period_ns = 0;       // T; 0: the watchdog is off (no period known)
  // LoopWatchdog.plant_lost_periods x T (lockstep: at least the stall bound)
  std::int64_t plant_lost_ns = 0;
  std::int64_t filter_lost_ns = 0;  // LoopWatchdog.filter_lost_periods x T
  std::uint64_t samples = 0;        // samples in the run (last seq samples-1); 0: unknown
  // Lockstep: a pending sample's re-send (RigTiming.lockstep_resend_s) is owed;
  // none for this long is "plant lost": at least plant_lost_ns and
  // LoopWatchdog.plant_lost_resends re-send intervals. 0: re-sends unknown,
  // a pending sample owes nothing.
  std::int64_t pending_lost_ns = 0;
};

class LoopWatchdog {
 public:
  explicit LoopWatchdog(const LoopWatchdogSettings& s) : s_(s) {}

  // A sensor sample arrived (new or re-sent): the plant is there.
  void on_sensor(std::uint64_t seq, std::int64_t now_ns);
  // The supervisor answered sample seq (a valve command went out).
  void on_answered(std::uint64_t seq, std::int64_t now_ns);
  void on_filtered(std::uint64_t seq, std::int64_t now_ns);
  // Judges at now; true when a verdict changed (set or cleared).
  bool poll(std::int64_t now_ns);
  // Forget the plant's progress: a new incarnation starts again at seq 0.
  void restart_plant();

  // The plant sent something (a re-send, a newer sample) after wall time t:
  // its peers had a second chance at what they lack. Lockstep with re-sends
  // unknown (pending_lost_ns 0): always, since nothing else can be judged.
  bool plant_sent_after(std::int64_t t) const {
    return (s_.lockstep && s_.pending_lost_ns == 0) || plant_heard_ns_ > t;
  }

  // "plant lost: no sensor sample for 12 ms of wall time after sample 1234", or empty.
  const std::string& plant_lost() const { return plant_lost_; }
  const std::string& filter_lost() const { return filter_lost_; }
  // The filter has done its part for sample seq: its filtered state (or a
  // later one) arrived and it answered every re-send of the newest sample
  // since, or the filter was never heard (nothing to judge by). A lockstep
  // stall blames the controller only then: a filter killed after its answer
  // reached the supervisor but not the controller answers no re-send, and is
  // the one lost.
  bool filter_answered(std::uint64_t seq) const {
    return !filtered_seq_ || (*filtered_seq_ >= seq && !unfiltered_since_ns_);
  }

 private:
  struct Bound {
    std::optional<std::int64_t> suspect_ns;  // first poll past the bound
  };
  // Past `bound` since `since` at two polls a period apart.
  bool confirmed(Bound& b, std::int64_t since, std::int64_t bound, std::int64_t now) const;
  bool pending() const { return sensor_seq_ && (!answered_seq_ || *answered_seq_ < *sensor_seq_); }
  bool past_the_end() const;
  bool plant_owes() const;

  LoopWatchdogSettings s_;
  std::optional<std::uint64_t> sensor_seq_;    // newest sensor sample
  std::int64_t plant_heard_ns_ = 0;            // newest sensor arrival
  std::optional<std::uint64_t> answered_seq_;  // newest sample answered
  std::int64_t answered_ns_ = 0;
  std::optional<std::uint64_t> filtered_seq_;
  std::optional<std::int64_t> unfiltered_since_ns_;  // a sample waits for its filtered state
  Bound plant_bound_;
  Bound filter_bound_;
  std::string plant_lost_;
  std::string filter_lost_;
};

}  // namespace ehs::supervisor
