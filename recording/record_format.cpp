#include "recording/record_format.h"

#include <zlib.h>

namespace ehs::recording::format {
namespace {
constexpr unsigned kVarintPayloadBits = 7;
constexpr std::uint32_t kVarintPayloadMask = 0x7F;
constexpr std::uint32_t kVarintContinue = 0x80;
constexpr unsigned kByteBits = 8;
constexpr std::uint32_t kByteMask = 0xFF;
}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  // zlib's crc32 (zlib1g-dev, already pulled in by libprotobuf-dev): table
  // driven and vectorised, so no hand-written table is needed.
  uLong crc = ::crc32(0L, Z_NULL, 0);
  crc = ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()),
                static_cast<uInt>(bytes.size()));
  return static_cast<std::uint32_t>(crc);
}

void append_preamble(std::string& out) {
  out.append(kMagic.data(), kMagic.size());
  out.push_back(static_cast<char>(kVersion & kByteMask));
  out.push_back(static_cast<char>((kVersion >> kByteBits) & kByteMask));
}

void append_varint32(std::uint32_t value, std::string& out) {
  while (value > kVarintPayloadMask) {
    out.push_back(static_cast<char>((value & kVarintPayloadMask) | kVarintContinue));
    value >>= kVarintPayloadBits;
  }
  out.push_back(static_cast<char>(value));
}

void append_le32(std::uint32_t value, std::string& out) {
  for (std::size_t i = 0; i < kCrcBytes; ++i) {
    out.push_back(static_cast<char>((value >> (kByteBits * i)) & kByteMask));
  }
}

std::uint32_t read_le32(const unsigned char* bytes) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < kCrcBytes; ++i) {
    value |= static_cast<std::uint32_t>(bytes[i]) << (kByteBits * i);
  }
  return value;
}

void append_frame(std::string_view payload, std::string& out) {
  append_varint32(static_cast<std::uint32_t>(payload.size()), out);
  out.append(payload.data(), payload.size());
  append_le32(crc32(payload), out);
}

}  // namespace ehs::recording::format
