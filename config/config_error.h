#pragma once
// A configuration problem, with everything a person needs to fix it:
// the file, the line (0 when unknown), the field path and the offending value.
// Control bytes in the message are escaped (common/printable_text.h).

#include <stdexcept>
#include <string>

namespace ehs::config {

// A number as an error message quotes it (10 significant digits: the value
// as written in a file, without binary noise).
std::string config_value_text(double v);

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string field, std::string problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

}  // namespace ehs::config
