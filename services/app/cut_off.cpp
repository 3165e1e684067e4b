#include "services/app/cut_off.h"

#include <cstdio>

#include "services/app/exit_codes.h"
#include "services/app/log_line.h"
#include "services/app/rig_config.h"

namespace ehs::services {

bool CutOffTimer::update(const std::vector<int>& input_writers,
                         const std::vector<int>& output_readers, std::int64_t now_ns) {
  if (limit_ns_ <= 0 || input_writers.empty()) return false;
  if (fired_) return true;
  if (seen_.size() != input_writers.size()) seen_.assign(input_writers.size(), false);
  bool all_seen = true;
  bool any_matched = false;
  for (std::size_t i = 0; i < input_writers.size(); ++i) {
    seen_[i] = seen_[i] || input_writers[i] > 0;
    all_seen = all_seen && seen_[i];
    any_matched = any_matched || input_writers[i] > 0;
  }
  for (const int n : output_readers) any_matched = any_matched || n > 0;
  armed_ = armed_ || all_seen;
  if (!armed_ || any_matched) {
    unmatched_since_ns_.reset();
    return false;
  }
  if (!unmatched_since_ns_) unmatched_since_ns_ = now_ns;
  fired_ = now_ns - *unmatched_since_ns_ > limit_ns_;
  return fired_;
}

CutOffWatch::CutOffWatch(const config::RigTiming& timing, const char* service)
    : service_(service),
      limit_s_(timing.exit_when_cut_off_s()),
      timer_(to_ns(timing.exit_when_cut_off_s())) {}

bool CutOffWatch::ok(std::int64_t now_ns) {
  if (limit_s_ <= 0) return true;
  if (timer_.fired()) return false;
  in_counts_.resize(inputs_.size());
  out_counts_.resize(outputs_.size());
  for (std::size_t i = 0; i < inputs_.size(); ++i) in_counts_[i] = inputs_[i]->matched_writers();
  for (std::size_t j = 0; j < outputs_.size(); ++j) out_counts_[j] = outputs_[j]();
  if (!timer_.update(in_counts_, out_counts_, now_ns)) return true;
  char text[160];
  std::snprintf(text, sizeof text, "every input%s has been unmatched for %.1f s (network cut?)",
                outputs_.empty() ? "" : " and output", limit_s_);
  what_ = text;
  log_line(service_, what_ + "; exiting with code " + std::to_string(kExitCutOff) +
                         " so the restart policy starts a fresh participant");
  return false;
}

}  // namespace ehs::services
