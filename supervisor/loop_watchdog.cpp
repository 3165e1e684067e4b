#include "supervisor/loop_watchdog.h"

#include <algorithm>
#include <cstdio>

namespace ehs::supervisor {
namespace {

std::string ms_text(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f ms", static_cast<double>(ns) * 1e-6);
  return buf;
}

}  // namespace

void LoopWatchdog::on_sensor(std::uint64_t seq, std::int64_t now_ns) {
  if (!sensor_seq_ || seq > *sensor_seq_) {
    sensor_seq_ = seq;
    if (!unfiltered_since_ns_ && (!filtered_seq_ || *filtered_seq_ < seq)) {
      unfiltered_since_ns_ = now_ns;
    }
  } else if (seq == *sensor_seq_ && filtered_seq_ && !unfiltered_since_ns_) {
    // A re-send of the newest sample: a live filter answers it again
    // (relay_admission.h), so until it does the filter owes an answer.
    unfiltered_since_ns_ = now_ns;
  }
  plant_heard_ns_ = now_ns;
  plant_bound_ = {};
}

void LoopWatchdog::on_answered(std::uint64_t seq, std::int64_t now_ns) {
  if (!answered_seq_ || seq >= *answered_seq_) {
    answered_seq_ = seq;
    answered_ns_ = now_ns;
  }
}

void LoopWatchdog::on_filtered(std::uint64_t seq, std::int64_t now_ns) {
  filtered_seq_ = std::max(filtered_seq_.value_or(0), seq);
  filter_bound_ = {};
  if (sensor_seq_ && *filtered_seq_ < *sensor_seq_) {
    unfiltered_since_ns_ = now_ns;  // alive, with more to do
  } else {
    unfiltered_since_ns_.reset();
  }
}

void LoopWatchdog::restart_plant() {
  sensor_seq_.reset();
  answered_seq_.reset();
  filtered_seq_.reset();
  unfiltered_since_ns_.reset();
  plant_bound_ = {};
  filter_bound_ = {};
}

bool LoopWatchdog::past_the_end() const {
  // Real time: a plant that overran at the end skips its last samples
  // unpublished, so the final bound is a tail, not one sample.
  const std::uint64_t tail =
      s_.lockstep ? 1 : 1 + static_cast<std::uint64_t>(s_.plant_lost_ns / s_.period_ns);
  return s_.samples > 0 && *sensor_seq_ + tail >= s_.samples;
}

bool LoopWatchdog::plant_owes() const {
  if (!sensor_seq_) return false;
  if (!s_.lockstep) return answered_seq_ && !past_the_end();
  // Lockstep: a re-send while the newest is pending, the next sample once it
  // was answered (none after the last).
  return pending() ? s_.pending_lost_ns > 0 : !past_the_end();
}

bool LoopWatchdog::confirmed(Bound& b, std::int64_t since, std::int64_t bound,
                             std::int64_t now) const {
  if (now - since <= bound) {
    b.suspect_ns.reset();
    return false;
  }
  if (!b.suspect_ns) b.suspect_ns = now;
  return now - *b.suspect_ns >= s_.period_ns;
}

bool LoopWatchdog::poll(std::int64_t now_ns) {
  if (s_.period_ns <= 0) return false;
  const std::string plant_was = plant_lost_;
  const std::string filter_was = filter_lost_;
  if (!plant_owes()) {
    plant_bound_ = {};
    plant_lost_.clear();
  } else {
    // Lockstep: the next sample from the answer on, a re-send from the
    // newest send; real time: from the newest sample.
    const bool resend = s_.lockstep && pending();
    const std::int64_t since =
        s_.lockstep && !resend ? std::max(plant_heard_ns_, answered_ns_) : plant_heard_ns_;
    const std::int64_t bound = resend ? s_.pending_lost_ns : s_.plant_lost_ns;
    if (confirmed(plant_bound_, since, bound, now_ns)) {
      if (plant_lost_.empty()) {
        plant_lost_ = "plant lost: no sensor sample for " + ms_text(now_ns - since) +
                      " of wall time after sample " + std::to_string(*sensor_seq_);
      }
    } else {
      plant_lost_.clear();
    }
  }
  if (!filtered_seq_ || !unfiltered_since_ns_) {
    filter_bound_ = {};
    filter_lost_.clear();
  } else if (filter_lost_.empty() && !plant_sent_after(*unfiltered_since_ns_)) {
    filter_bound_ = {};  // it may lack only what the plant never sent it
  } else if (confirmed(filter_bound_, *unfiltered_since_ns_, s_.filter_lost_ns, now_ns)) {
    if (filter_lost_.empty()) {
      filter_lost_ = "filter lost: no filtered state for " +
                     ms_text(now_ns - *unfiltered_since_ns_) + " of wall time after sample " +
                     std::to_string(*filtered_seq_);
    }
  } else {
    filter_lost_.clear();
  }
  return plant_lost_ != plant_was || filter_lost_ != filter_was;
}

}  // namespace ehs::supervisor
