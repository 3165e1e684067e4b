#pragma once
// A problem in a user's input file (e.g. an open-loop valve-current CSV),
// naming the file, the line (0 when the file as a whole is at fault) and what
// is wrong, quoting the offending value.

#include <stdexcept>
#include <string>

namespace ehs::plant {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& problem)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                           problem),
        file_(file),
        line_(line) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

}  // namespace ehs::plant
