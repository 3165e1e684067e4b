#pragma once
// A recording that cannot be read or written, with what a person needs to find
// the problem: the file, the byte offset (of the record at fault, or where the
// operation failed) and what is wrong.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace ehs::recording {

class RecordingError : public std::runtime_error {
 public:
  RecordingError(std::string file, std::uint64_t offset, std::string problem);

  const std::string& file() const { return file_; }
  std::uint64_t offset() const { return offset_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::uint64_t offset_;
  std::string problem_;
};

}  // namespace ehs::recording
