#pragma once
// The MCAP container format (https://mcap.dev/spec, major version 0): the
// constants and the little-endian primitives its records are built from.
// A record is <opcode u8><content length u64><content>; strings and byte
// arrays carry a u32 length, maps and arrays a u32 byte length, chunk and
// attachment data a u64 length.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace ehs::recording::mcap {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': at the start and at the end of a file.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Opcode byte + u64 content length.
inline constexpr std::size_t kRecordPrefixBytes = 9;
// Footer content: summary_start u64, summary_offset_start u64, summary_crc u32.
inline constexpr std::size_t kFooterContentBytes = 20;
inline constexpr std::size_t kFooterRecordBytes = kRecordPrefixBytes + kFooterContentBytes;

inline constexpr std::string_view kCompressionNone{};
inline constexpr std::string_view kCompressionZstd{"zstd"};

using StringMap = std::map<std::string, std::string>;

// IEEE 802.3 CRC-32 (zlib's crc32; MCAP's CRC), continuing from `crc`.
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

// Appends little-endian fields to a record under construction.
class RecordBuilder {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(std::string_view s);        // u32 length + bytes
  void bytes64(std::string_view s);    // u64 length + bytes
  void raw(std::string_view s) { out_.append(s); }
  void map(const StringMap& m);        // u32 byte length + (str, str)...
  std::string& data() { return out_; }

 private:
  void le(std::uint64_t v, int n);
  std::string out_;
};

// <opcode><u64 length><content>.
std::string frame(Op op, std::string_view content);

// Reads little-endian fields from a record's content; every read checks the
// bounds and sets ok() false (returning zeros/empties) once it would overrun.
class FieldReader {
 public:
  explicit FieldReader(std::string_view content) : in_(content) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string_view str();       // u32 length + bytes
  std::string_view bytes64();   // u64 length + bytes
  std::string_view rest();      // everything not read yet
  StringMap map();
  // u32 byte length, then the bytes of the array (for the caller to parse).
  std::string_view array();
  bool ok() const { return ok_; }
  std::size_t remaining() const { return in_.size() - pos_; }

 private:
  std::uint64_t le(int n);
  std::string_view take(std::uint64_t n);
  std::string_view in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace ehs::recording::mcap
