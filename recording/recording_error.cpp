#include "recording/recording_error.h"

#include <utility>

namespace ehs::recording {

RecordingError::RecordingError(std::string file, std::uint64_t offset, std::string problem)
    : std::runtime_error(file + ": offset " + std::to_string(offset) + ": " + problem),
      file_(std::move(file)),
      offset_(offset),
      problem_(std::move(problem)) {}

}  // namespace ehs::recording
