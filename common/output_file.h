#pragma once
// Writing one output file: opened, filled by `writer(std::ostream&)`, flushed
// and checked. Throws std::runtime_error naming the path when it cannot be
// opened or a write failed (a full disk), so no caller reports success over a
// truncated file.

#include <fstream>
#include <stdexcept>
#include <string>

namespace ehs {

template <typename Writer>
void write_file(const std::string& path, Writer&& writer) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  writer(out);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace ehs
