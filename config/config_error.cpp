#include "config/config_error.h"

namespace ehs::config {
namespace {
std::string format(const std::string& file, int line, const std::string& field,
                   const std::string& problem) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  std::string what = where + ": ";
  if (!field.empty()) what += "field '" + field + "': ";
  return what + problem;
}
}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string field, std::string problem)
    : std::runtime_error(format(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

}  // namespace ehs::config
