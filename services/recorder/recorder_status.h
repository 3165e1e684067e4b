#pragma once
// What ehs-recorder says on ehs/service_state while ACTIVE: how many of the
// four loop topics have a matched writer. ehs-rig starts the plant only once
// the recorder hears the filter, controller and supervisor, so the first
// samples of a run are in the file (loop topics are volatile: a reader
// matched late misses what was published before).

#include <cstdlib>
#include <string>

namespace ehs::services::recorder {

inline constexpr int kLoopTopics = 4;  // sensor, filtered, request, command
inline constexpr const char* kMatchedPrefix = "loop writers matched: ";

inline std::string matched_detail(int topics_matched) {
  return kMatchedPrefix + std::to_string(topics_matched) + " of " + std::to_string(kLoopTopics);
}

// -1 when the detail is not one of matched_detail's.
inline int matched_from_detail(const std::string& detail) {
  const auto at = detail.find(kMatchedPrefix);
  if (at == std::string::npos) return -1;
  return std::atoi(detail.c_str() + at + std::char_traits<char>::length(kMatchedPrefix));
}

}  // namespace ehs::services::recorder
