#pragma once
// RigTiming.exit_when_cut_off_s: a service that has lost every peer leaves
// with kExitCutOff so its restart policy starts a fresh participant. A Fast
// DDS 2.9 participant keeps the interfaces it had at creation: after `docker
// network disconnect` + `connect` nobody rediscovers it (docs/distributed-rig.md,
// known limits).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "idl/ehs_rig.pb.h"
#include "services/pubsub/dds_participant.h"

namespace ehs::services {

// The rule as a pure timer (the clock is an argument). Armed once every input
// has had a matched writer; then fires when no input has a matched writer and
// no output a matched reader for longer than the limit, and stays fired.
// Outputs count too: a service whose plant finished (its input gone, its
// readers still there) is not cut off, a service without any peer is.
class CutOffTimer {
 public:
  // limit_ns <= 0: never fires.
  explicit CutOffTimer(std::int64_t limit_ns) : limit_ns_(limit_ns) {}
  // input_writers[i]: writers matched to input i now; output_readers[j]:
  // readers matched to output j now. Same sizes at every call.
  bool update(const std::vector<int>& input_writers, const std::vector<int>& output_readers,
              std::int64_t now_ns);
  bool armed() const { return armed_; }
  bool fired() const { return fired_; }
  // Since when nothing is matched (while armed), for the log line.
  std::optional<std::int64_t> unmatched_since_ns() const { return unmatched_since_ns_; }

 private:
  std::int64_t limit_ns_;
  std::vector<bool> seen_;  // input i had a matched writer once
  bool armed_ = false;
  bool fired_ = false;
  std::optional<std::int64_t> unmatched_since_ns_;
};

// A service's CutOffTimer on its DDS readers and writers.
class CutOffWatch {
 public:
  CutOffWatch(const config::RigTiming& timing, const char* service);
  // The loop inputs and outputs to judge; they must outlive every ok() call.
  void input(const Subscription& reader) { inputs_.push_back(&reader); }
  template <class T>
  void output(const Publisher<T>& writer) {
    outputs_.push_back([&writer] { return writer.matched_readers(); });
  }
  // Call from the service's loop: false, after logging why, once the service
  // has been cut off for exit_when_cut_off_s; it should then deactivate and
  // return kExitCutOff.
  bool ok(std::int64_t now_ns);
  // "every input and output has been unmatched for 5.0 s (network cut?)".
  const std::string& what() const { return what_; }

 private:
  const char* service_;
  double limit_s_;
  CutOffTimer timer_;
  std::vector<const Subscription*> inputs_;
  std::vector<std::function<int()>> outputs_;
  std::vector<int> in_counts_, out_counts_;
  std::string what_;
};

}  // namespace ehs::services
