#include "services/timing/writer_pairing.h"

#include <cstdio>
#include <utility>

namespace ehs::services {

std::string participant_prefix_text(const WriterId& w) {
  std::string s;
  char byte[4];
  for (std::size_t i = 0; i < 12; ++i) {
    std::snprintf(byte, sizeof byte, i == 0 ? "%02x" : ".%02x", w[i]);
    s += byte;
  }
  return s;
}

std::string origin_text(const SampleOrigin& o) {
  if (!o.known) return "";
  std::string who = o.participant.empty() ? std::string("unnamed") : o.participant;
  if (!o.identity.empty()) who += ", identity " + o.identity;
  return participant_prefix_text(o.writer) + " (" + who + ")";
}

WriterPairing::WriterPairing(std::string topic, std::string producer)
    : topic_(std::move(topic)), producer_(std::move(producer)) {}

bool WriterPairing::admit(const SampleOrigin& from) {
  if (!from.known) return true;
  if (paired_ && *paired_ == from.writer) return true;
  if (!paired_ && (producer_.empty() || from.participant == producer_)) {
    paired_ = from.writer;
    if (ever_paired_) ++repairings_;
    ever_paired_ = true;
    return true;
  }
  ++foreign_;
  if (!last_foreign_ || *last_foreign_ != from.writer) {
    last_foreign_ = from.writer;
    foreign_text_ = "foreign writer on " + topic_ + " from participant " +
                    participant_prefix_text(from.writer) +
                    (from.participant.empty() ? std::string(" (unnamed)")
                                              : " (" + from.participant + ")");
  }
  return false;
}

std::optional<bool> WriterPairing::on_liveliness(const SampleOrigin& w, bool alive) {
  const bool producer = !w.known || producer_.empty() || w.participant == producer_ ||
                        (paired_ && *paired_ == w.writer);
  if (!producer) return std::nullopt;
  if (alive) {
    alive_.insert(w.writer);
  } else {
    alive_.erase(w.writer);
  }
  return producer_alive();
}

bool WriterPairing::producer_alive() const {
  return paired_ ? alive_.count(*paired_) > 0 : !alive_.empty();
}

void WriterPairing::writer_gone(const WriterId& w) {
  if (paired_ && *paired_ == w) paired_.reset();
  alive_.erase(w);  // unmatched without a liveliness loss first: not alive either
}

}  // namespace ehs::services
