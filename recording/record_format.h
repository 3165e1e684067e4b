#pragma once
// Byte layout of a recording file (docs/recording.md):
//
//   preamble  "EHSREC" (6 bytes) + format version (uint16, little endian)
//   frame*    varint32 length L + L bytes of a serialized ehs.recording.Record
//             + CRC-32 of those L bytes (uint32, little endian)
//
// The first frame holds the Header. The CRC is zlib's CRC-32 (IEEE 802.3
// polynomial, the one in gzip and PNG).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace ehs::recording::format {

inline constexpr std::array<char, 6> kMagic = {'E', 'H', 'S', 'R', 'E', 'C'};
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kPreambleBytes = kMagic.size() + sizeof(std::uint16_t);

// Far above any real record (a header with the full config is a few kB), low
// enough that a corrupt length prefix is caught before it allocates.
inline constexpr std::uint32_t kMaxRecordBytes = 1U << 20;
// A varint32 takes at most 5 bytes (7 payload bits each).
inline constexpr std::size_t kMaxVarintBytes = 5;
inline constexpr std::size_t kCrcBytes = 4;

std::uint32_t crc32(std::string_view bytes);

void append_preamble(std::string& out);
void append_varint32(std::uint32_t value, std::string& out);
void append_le32(std::uint32_t value, std::string& out);
std::uint32_t read_le32(const unsigned char* bytes);

// varint(L) + payload + crc32(payload). The caller checks 0 < L <= kMaxRecordBytes.
void append_frame(std::string_view payload, std::string& out);

}  // namespace ehs::recording::format
