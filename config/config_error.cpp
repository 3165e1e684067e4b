#include "config/config_error.h"

#include <sstream>

#include "common/printable_text.h"

namespace ehs::config {
namespace {
std::string format(const std::string& file, int line, const std::string& field,
                   const std::string& problem) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  std::string what = where + ": ";
  if (!field.empty()) what += "field '" + field + "': ";
  // The file name and the problem may quote the file's bytes.
  return printable_text(what + problem);
}
}  // namespace

std::string config_value_text(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

ConfigError::ConfigError(std::string file, int line, std::string field, std::string problem)
    : std::runtime_error(format(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

}  // namespace ehs::config
