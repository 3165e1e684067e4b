#include "recording/mcap/mcap_format.h"

#include <zlib.h>

namespace ehs::recording::mcap {

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  // zlib takes uInt lengths: feed large buffers in pieces.
  constexpr std::size_t kPiece = 1U << 30;
  uLong c = crc;
  while (!bytes.empty()) {
    const std::size_t n = bytes.size() < kPiece ? bytes.size() : kPiece;
    c = ::crc32(c, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n));
    bytes.remove_prefix(n);
  }
  return static_cast<std::uint32_t>(c);
}

void RecordBuilder::le(std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}

void RecordBuilder::str(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  out_.append(s);
}

void RecordBuilder::bytes64(std::string_view s) {
  u64(s.size());
  out_.append(s);
}

void RecordBuilder::map(const StringMap& m) {
  RecordBuilder entries;
  for (const auto& [k, v] : m) {
    entries.str(k);
    entries.str(v);
  }
  str(entries.data());
}

std::string frame(Op op, std::string_view content) {
  RecordBuilder b;
  b.u8(static_cast<std::uint8_t>(op));
  b.u64(content.size());
  b.raw(content);
  return std::move(b.data());
}

std::uint64_t FieldReader::le(int n) {
  const std::string_view b = take(static_cast<std::uint64_t>(n));
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[i])) << (8 * i);
  }
  return v;
}

std::string_view FieldReader::take(std::uint64_t n) {
  if (!ok_ || n > remaining()) {
    ok_ = false;
    return {};
  }
  const std::string_view out = in_.substr(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return out;
}

std::string_view FieldReader::str() { return take(u32()); }
std::string_view FieldReader::bytes64() { return take(u64()); }
std::string_view FieldReader::array() { return take(u32()); }

std::string_view FieldReader::rest() { return take(remaining()); }

StringMap FieldReader::map() {
  FieldReader entries(take(u32()));
  StringMap m;
  while (ok_ && entries.ok() && entries.remaining() > 0) {
    const std::string_view k = entries.str();
    const std::string_view v = entries.str();
    if (entries.ok()) m.emplace(std::string(k), std::string(v));
  }
  if (!entries.ok()) ok_ = false;
  return m;
}

}  // namespace ehs::recording::mcap
