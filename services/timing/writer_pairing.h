#pragma once
// The one writer a consumer of a loop topic takes samples from (issue 11,
// finding 1). DDS lets any participant of the domain write any topic; each
// loop topic has one producer (ehs-plant writes ehs/sensor_sample, ...). The
// consumer pairs with one writer, known by its identity (SampleOrigin: the
// writer's GUID and its participant's name), applies samples only from it, and
// counts every other writer's samples as foreign, with a name for the report:
//   "foreign writer on ehs/valve_command from participant 01.0f... (intruder)".
//
// Pairing: the first writer heard whose participant has the producer's name
// (any writer when no producer is named).
// A writer of another name is never paired. When the paired writer is gone
// (unmatched, or its liveliness lost), the next writer of the producer's name
// that is heard pairs: a restarted producer rejoins under its new identity.
// A sample without a known origin (the in-memory twin) is the paired one's.
// Pure: no DDS, no clock; not thread-safe (the owning node serialises calls).

#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include "services/timing/sample_origin.h"

namespace ehs::services {

class WriterPairing {
 public:
  WriterPairing(std::string topic, std::string producer);

  // True: the sample comes from the paired writer (pairing it if it may be).
  bool admit(const SampleOrigin& from);
  // That writer left (unmatched, liveliness lost): a successor may pair.
  void writer_gone(const WriterId& w);
  // Liveliness per writer. A stranger's change is ignored (nullopt); for a
  // writer of the producer's name it returns whether the producer is alive
  // now: the paired writer alive or, unpaired, any such writer alive. A
  // successor's "alive" may come before its predecessor's loss (a restarted
  // controller within the lease): the set keeps it for writer_gone.
  std::optional<bool> on_liveliness(const SampleOrigin& w, bool alive);
  bool producer_alive() const;

  bool paired() const { return paired_.has_value(); }
  std::uint64_t foreign_samples() const { return foreign_; }
  // The newest foreign writer, as reported; empty when there was none.
  const std::string& foreign_writer() const { return foreign_text_; }
  // Times a successor paired after the paired writer was gone.
  std::uint32_t repairings() const { return repairings_; }

 private:
  std::string topic_;
  std::string producer_;
  std::optional<WriterId> paired_;
  bool ever_paired_ = false;
  std::uint64_t foreign_ = 0;
  std::optional<WriterId> last_foreign_;
  std::string foreign_text_;
  std::uint32_t repairings_ = 0;
  std::set<WriterId> alive_;  // producer writers alive (liveliness)
};

}  // namespace ehs::services
