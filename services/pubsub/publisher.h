#pragma once
// The small publish/subscribe interface the loop logic is written against.
// Two implementations: Fast DDS (dds_participant.h) and an in-memory twin
// (in_memory_bus.h) that runs the whole loop in one process for tests.
// Subscriptions deliver through callbacks; the loop logic (services/nodes/)
// guards its own state, since DDS may call from several threads.

#include <cstdint>
#include <functional>

#include "services/timing/sample_origin.h"

namespace ehs::services {

template <class T>
class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual void publish(const T& sample) = 0;
  // Readers currently matched (DDS discovery); the twin reports its subscribers.
  virtual int matched_readers() const = 0;
  // Reliable topics: blocks until every matched reader acknowledged what was
  // published, or the timeout; true when all did. Best-effort: true at once.
  virtual bool wait_acknowledged(double timeout_s) = 0;
  // DDS offered-deadline misses since the writer was created: the topic was
  // not written within the deadline it offers (loop_timing_qos.h). A gap
  // counts once a later write closed it: Fast DDS counts a miss every
  // deadline after the last write for as long as the writer lives, and the
  // silence after a run's last sample is no miss of the loop.
  virtual std::uint64_t offered_deadline_misses() const = 0;
};

// Called with every valid sample and the wall-clock time it was received, ns.
template <class T>
using SampleHandler = std::function<void(const T& sample, std::int64_t receive_ns)>;

// The same, with who wrote it (the loop topics' consumers pair with one writer:
// services/timing/writer_pairing.h).
template <class T>
using SourcedHandler =
    std::function<void(const T& sample, const SampleOrigin& from, std::int64_t receive_ns)>;

// What a subscription reports besides samples. Empty members are not called.
struct ReaderEvents {
  // One writer of the topic became alive (true) or lost its liveliness or
  // left (false). Per writer: a consumer judges the one it is paired with,
  // whatever other writers on the topic do (issue 11).
  std::function<void(const SampleOrigin& writer, bool alive, std::int64_t now_ns)> on_liveliness;
  // DDS requested-deadline missed; total count since the reader was created.
  std::function<void(std::uint64_t total_count, std::int64_t now_ns)> on_deadline_missed;
  // Number of writers now matched.
  std::function<void(int matched_writers, std::int64_t now_ns)> on_matched;
  // One writer left: unmatched, or its liveliness lost (its pairing ends).
  std::function<void(const WriterId& writer, std::int64_t now_ns)> on_writer_gone;
};

}  // namespace ehs::services
