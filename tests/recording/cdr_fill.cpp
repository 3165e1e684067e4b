#include "tests/recording/cdr_fill.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace ehs::recording::testing {

std::string cdr_with_every_field(const TopicSchema& schema, int seed,
                                 std::vector<FieldValue>* expected) {
  std::string out("\x00\x01\x00\x00", 4);
  std::size_t body = 0;
  auto align = [&](std::size_t n) {
    while (body % n != 0) {
      out.push_back('\0');
      ++body;
    }
  };
  auto put = [&](std::uint64_t v, std::size_t n) {
    align(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    body += n;
  };
  int i = 0;
  for (const auto& [name, type] : Ros2MsgDecoder(schema.text).field_types()) {
    ++i;
    const auto k = static_cast<std::uint64_t>(seed * 100 + i);
    if (type == "float64") {
      const double v = 1.0 / 3.0 * static_cast<double>(k) + 1e-7;
      std::uint64_t raw = 0;
      std::memcpy(&raw, &v, 8);
      put(raw, 8);
      expected->push_back(v);
    } else if (type == "uint64") {
      put(k * 1000003ULL, 8);
      expected->push_back(k * 1000003ULL);
    } else if (type == "int64") {
      const auto v = -static_cast<std::int64_t>(k) * 7919;
      put(static_cast<std::uint64_t>(v), 8);
      expected->push_back(v);
    } else if (type == "uint32") {
      put(k % 2, 4);
      expected->push_back(std::uint64_t{k % 2});
    } else if (type == "bool") {
      put(k % 2, 1);
      expected->push_back(k % 2 == 1);
    } else if (type == "string") {
      const std::string s = name + " #" + std::to_string(k);
      put(s.size() + 1, 4);
      out += s;
      out.push_back('\0');
      body += s.size() + 1;
      expected->push_back(s);
    } else {
      throw std::logic_error(std::string(schema.type) + "." + name + ": no test value for " + type);
    }
  }
  return out;
}

}  // namespace ehs::recording::testing
