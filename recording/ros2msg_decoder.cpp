#include "recording/ros2msg_decoder.h"

#include "common/number_text.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ehs::recording {
namespace {

struct Primitive {
  std::size_t size;
  char kind;  // 'u' unsigned, 'i' signed, 'f' float, 'b' bool
};

const std::map<std::string, Primitive>& primitives() {
  static const std::map<std::string, Primitive> p = {
      {"uint8", {1, 'u'}},  {"byte", {1, 'u'}},   {"char", {1, 'u'}},  {"uint16", {2, 'u'}},
      {"uint32", {4, 'u'}}, {"uint64", {8, 'u'}}, {"int8", {1, 'i'}},  {"int16", {2, 'i'}},
      {"int32", {4, 'i'}},  {"int64", {8, 'i'}},  {"float32", {4, 'f'}}, {"float64", {8, 'f'}},
      {"bool", {1, 'b'}},
  };
  return p;
}

std::string short_name(const std::string& type) {
  const auto slash = type.rfind('/');
  return slash == std::string::npos ? type : type.substr(slash + 1);
}

class Cursor {
 public:
  explicit Cursor(std::string_view body) : in_(body) {}
  std::string_view take(std::size_t n, std::size_t align) {
    if (align > 1) pos_ = (pos_ + align - 1) / align * align;
    if (pos_ > in_.size() || n > in_.size() - pos_) {
      throw std::runtime_error("message too short: needs byte " + std::to_string(pos_ + n) +
                               " of " + std::to_string(in_.size()));
    }
    const std::string_view out = in_.substr(pos_, n);
    pos_ += n;
    return out;
  }
  std::uint64_t uint(std::size_t n) {
    const std::string_view b = take(n, n);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{static_cast<unsigned char>(b[i])} << (8 * i);
    return v;
  }

 private:
  std::string_view in_;
  std::size_t pos_ = 0;
};

}  // namespace

Ros2MsgDecoder::Ros2MsgDecoder(std::string_view text) {
  types_.push_back({"", {}});
  std::istringstream in{std::string(text)};
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string type, name, extra;
    if (!(words >> type)) continue;
    if (type.find_first_not_of('=') == std::string::npos) continue;  // separator
    if (type == "MSG:") {
      if (!(words >> name)) throw std::invalid_argument("schema line " + std::to_string(n) + ": MSG without a name");
      types_.push_back({short_name(name), {}});
      continue;
    }
    if (!(words >> name) || (words >> extra)) {
      throw std::invalid_argument("schema line " + std::to_string(n) + ": '" + line +
                                  "' is not 'TYPE name' (constants and defaults are not supported)");
    }
    Field f{type, name, 0};
    if (const auto open = type.find('['); open != std::string::npos) {
      const auto close = type.find(']', open);
      const std::string count = type.substr(open + 1, close - open - 1);
      if (close == std::string::npos || count.empty() || count.find_first_not_of("0123456789") != std::string::npos) {
        throw std::invalid_argument("schema line " + std::to_string(n) + ": only fixed arrays T[N] are supported");
      }
      f.count = std::stoi(count);
      f.type = type.substr(0, open);
    }
    types_.back().fields.push_back(f);
  }
  // Every type used must be defined (checked now, not while decoding).
  for (const Type& t : types_) {
    for (const Field& f : t.fields) {
      if (f.type != "string" && primitives().count(f.type) == 0) (void)type_named(short_name(f.type));
    }
  }
}

const Ros2MsgDecoder::Type& Ros2MsgDecoder::type_named(const std::string& name) const {
  for (std::size_t i = 1; i < types_.size(); ++i) {
    if (types_[i].name == name) return types_[i];
  }
  throw std::invalid_argument("schema: type '" + name + "' is used but not defined");
}

std::vector<std::string> Ros2MsgDecoder::field_names() const {
  std::vector<std::string> out;
  for (auto& [name, type] : field_types()) out.push_back(std::move(name));
  return out;
}

std::vector<std::pair<std::string, std::string>> Ros2MsgDecoder::field_types() const {
  std::vector<std::pair<std::string, std::string>> out;
  struct Walk {
    const Ros2MsgDecoder& d;
    std::vector<std::pair<std::string, std::string>>& out;
    void operator()(const Type& t, const std::string& prefix) const {
      for (const Field& f : t.fields) {
        const int n = f.count == 0 ? 1 : f.count;
        for (int i = 0; i < n; ++i) {
          const std::string name = prefix + f.name + (f.count ? "_" + std::to_string(i) : "");
          if (f.type == "string" || primitives().count(f.type)) {
            out.emplace_back(name, f.type);
          } else {
            (*this)(d.type_named(short_name(f.type)), name + ".");
          }
        }
      }
    }
  };
  Walk{*this, out}(types_[0], "");
  return out;
}

std::vector<DecodedField> Ros2MsgDecoder::decode(std::string_view cdr) const {
  if (cdr.size() < 4 || cdr[0] != 0 || cdr[1] != 1) {
    throw std::runtime_error("not little-endian classic CDR (encapsulation 00 01)");
  }
  Cursor c(cdr.substr(4));
  std::vector<DecodedField> out;
  struct Walk {
    const Ros2MsgDecoder& d;
    Cursor& c;
    std::vector<DecodedField>& out;
    void operator()(const Type& t, const std::string& prefix) const {
      for (const Field& f : t.fields) {
        const int n = f.count == 0 ? 1 : f.count;
        for (int i = 0; i < n; ++i) {
          const std::string name = prefix + f.name + (f.count ? "_" + std::to_string(i) : "");
          if (f.type == "string") {
            const auto len = static_cast<std::size_t>(c.uint(4));
            std::string_view s = c.take(len, 1);
            if (!s.empty() && s.back() == '\0') s.remove_suffix(1);
            out.push_back({name, std::string(s)});
            continue;
          }
          const auto p = primitives().find(f.type);
          if (p == primitives().end()) {
            (*this)(d.type_named(short_name(f.type)), name + ".");
            continue;
          }
          const std::uint64_t raw = c.uint(p->second.size);
          switch (p->second.kind) {
            case 'u': out.push_back({name, raw}); break;
            case 'b': out.push_back({name, raw != 0}); break;
            case 'i': {
              const unsigned bits = static_cast<unsigned>(8 * p->second.size);
              std::int64_t v = static_cast<std::int64_t>(raw);
              if (bits < 64 && (raw >> (bits - 1)) != 0) v = static_cast<std::int64_t>(raw | (~0ULL << bits));
              out.push_back({name, v});
              break;
            }
            default: {
              double v = 0;
              if (p->second.size == 8) {
                std::memcpy(&v, &raw, 8);
              } else {
                float x = 0;
                const auto r32 = static_cast<std::uint32_t>(raw);
                std::memcpy(&x, &r32, 4);
                v = static_cast<double>(x);
              }
              out.push_back({name, v});
            }
          }
        }
      }
    }
  };
  Walk{*this, c, out}(types_[0], "");
  return out;
}

std::string to_text(const FieldValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return exact_number(*d);
  if (const auto* u = std::get_if<std::uint64_t>(&v)) return std::to_string(*u);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return std::get<std::string>(v);
}

}  // namespace ehs::recording
