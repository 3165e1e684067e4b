#pragma once
// What a relay node (ehs-filter, ehs-controller) does with an arriving loop
// sample before its own work: a non-finite sample is rejected and counted, a
// stale one (older than the newest) or one out of sequence (sequence_guard.h)
// dropped, and a duplicate (a lockstep
// re-send) answered again with the answer already given, restamped so its
// age is the repeat's. Only a new, valid sample reaches the node's law.

#include <cstdint>
#include <optional>

#include "services/pubsub/publisher.h"
#include "services/timing/topic_monitor.h"
#include "services/topics/conversions.h"

namespace ehs::services {

// True when `m` is new and valid and the caller should process it.
template <class In, class Out>
bool admit_relay_input(const In& m, std::int64_t now_ns, TopicMonitor& monitor,
                       std::optional<Out>& last_answer, Publisher<Out>& out) {
  if (!is_finite(m)) {
    monitor.on_rejected();
    return false;
  }
  const Arrival a = monitor.on_sample(m.stamp(), now_ns);
  if (a == Arrival::kStale || a == Arrival::kOutOfSequence) return false;
  if (a == Arrival::kDuplicate) {
    if (last_answer && last_answer->stamp().seq() == m.stamp().seq()) {
      last_answer->stamp(answer_stamp(m.stamp(), now_ns));
      out.publish(*last_answer);
    }
    return false;
  }
  return true;
}

}  // namespace ehs::services
