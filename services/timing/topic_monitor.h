#pragma once
// Everything one service knows about the timing of one input topic: arrival
// verdicts (timing_classifier.h), age percentiles (latency_histogram.h), its
// own watchdog (arrival_watchdog.h) and the DDS signals (deadline missed,
// liveliness lost), the writer it is paired with (writer_pairing.h: samples
// of any other writer are counted as foreign and ignored), the run it follows
// (run_epoch.h: a new run of the plant restarts the sequence tracking),
// reported as a msg::TimingStats. Not thread-safe: the owning node
// serialises calls.

#include <cstdint>
#include <optional>
#include <string>

#include "idl/ehs_topics.h"
#include "services/timing/arrival_watchdog.h"
#include "services/timing/latency_histogram.h"
#include "services/timing/run_epoch.h"
#include "services/timing/sequence_guard.h"
#include "services/timing/timing_classifier.h"
#include "services/timing/writer_pairing.h"

namespace ehs::services {

class TopicMonitor {
 public:
  // producer: the participant name of the topic's one writer (topic_names.h);
  // empty: the first writer heard.
  // window: the paired writer's sequence sanity (sequence_guard.h).
  TopicMonitor(std::string topic, TimingThresholds thresholds, std::int64_t watchdog_period_ns,
               std::string producer = {}, SequenceWindow window = {});

  // True: from the paired writer, judge and apply it; false: foreign, counted, ignore it.
  bool admit(const SampleOrigin& from) { return pairing_.admit(from); }
  void writer_gone(const WriterId& w) { pairing_.writer_gone(w); }
  const WriterPairing& pairing() const { return pairing_; }

  // kOutOfSequence: rejected by the sequence guard or of another run
  // (counted, never the newest, judged no further): the caller drops it as if
  // it never came. A sample that starts a new run (run_epoch.h) restarts the
  // sequence first.
  Arrival on_sample(const msg::SampleStamp& stamp, std::int64_t receive_ns);
  // A new incarnation of the paired writer: its sequence starts afresh.
  void restart_sequence();
  // True once after a sample started a new run of the plant: the caller
  // resets its per-run state before it processes the next admitted sample.
  bool take_new_run();
  // Only samples of this run (the plant's own) are accepted.
  void pin_run(std::uint64_t run_id) { run_.pin(run_id); }
  void on_deadline_missed(std::uint64_t total_count) { deadline_misses_ = total_count; }
  // A writer's liveliness changed: whether the producer is alive now, or
  // nullopt for a stranger's (writer_pairing.h). Producer losses are counted.
  std::optional<bool> on_liveliness(const SampleOrigin& writer, bool alive) {
    const std::optional<bool> producer = pairing_.on_liveliness(writer, alive);
    if (producer && !alive) ++liveliness_lost_;
    return producer;
  }
  void add_overruns(std::uint64_t n) { overruns_ += n; }
  // A sample with NaN/Inf where the service acts on it: rejected, treated as missing.
  void on_rejected() { ++rejected_; }

  const std::string& topic() const { return topic_; }
  const TimingClassifier& classifier() const { return classifier_; }
  const ArrivalWatchdog& watchdog() const { return watchdog_; }
  const LatencyHistogram& ages() const { return ages_; }
  const SequenceGuard& sequence() const { return sequence_; }
  const RunEpoch& run() const { return run_; }

  msg::TimingStats report(const std::string& service, std::int64_t now_ns, bool final_report) const;

 private:
  std::string topic_;
  TimingClassifier classifier_;
  ArrivalWatchdog watchdog_;
  LatencyHistogram ages_;
  WriterPairing pairing_;
  SequenceGuard sequence_;
  RunEpoch run_;
  bool new_run_ = false;
  std::uint64_t deadline_misses_ = 0;
  std::uint64_t liveliness_lost_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t rejected_ = 0;
};

// One line for logs: "ehs/valve_command: 10000 received, 9990 on time, ...".
std::string describe(const msg::TimingStats& s);

}  // namespace ehs::services
