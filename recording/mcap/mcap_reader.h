#pragma once
// Reads a whole MCAP file (mcap_format.h) into memory: every record of the
// data section in file order, chunks decompressed (zstd or none) and checked
// against their CRC-32, the data-section CRC of the data-end record, the
// attachments' CRCs, and, when the file has one, the summary (statistics,
// checked against what was read) and its CRC.
//
// Bad files give one RecordingError naming the file, the offset and what is
// wrong (not MCAP, a CRC mismatch, a length past the end of a complete file,
// an unsupported compression, a chunk larger than the limit), never a crash.
// A file whose writer died (no data end, no footer, a record cut short) is
// not an error: everything up to the last complete record, i.e. every complete
// chunk, is returned with one warning about the lost tail.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "recording/mcap/mcap_format.h"

namespace ehs::recording::mcap {

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  StringMap metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string_view data;  // into McapFile's storage
};

struct Metadata {
  std::string name;
  StringMap entries;
};

struct Attachment {
  std::uint64_t log_time_ns = 0, create_time_ns = 0;
  std::string name, media_type, data;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ReadLimits {
  // A chunk that claims more is refused before anything is allocated.
  static constexpr std::uint64_t kDefaultMaxChunkBytes = 1ULL << 30;
  std::uint64_t max_chunk_bytes = kDefaultMaxChunkBytes;
};

struct McapFile {
  McapFile() = default;
  McapFile(McapFile&&) = default;
  McapFile& operator=(McapFile&&) = default;
  McapFile(const McapFile&) = delete;  // messages point into storage
  McapFile& operator=(const McapFile&) = delete;

  std::string path;
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  // file order
  std::vector<Metadata> metadata;
  std::vector<Attachment> attachments;
  std::uint64_t chunks = 0;  // complete chunks read
  // The summary section's statistics; absent when the file has no summary
  // (its writer died before close).
  std::optional<Statistics> summary;
  bool complete = false;  // data end, summary and footer present and valid
  std::string warning;    // empty when the file is whole

  const Channel* channel(std::uint16_t id) const;
  const Channel* channel_by_topic(std::string_view topic) const;
  const Metadata* metadata_named(std::string_view name) const;
  const Attachment* attachment_named(std::string_view name) const;

  std::deque<std::string> storage;  // decompressed chunks and records outside chunks
};

// Throws RecordingError (file, offset, what). A non-regular file (a named
// pipe, a directory) is refused without reading from it.
McapFile read_mcap(const std::string& path, const ReadLimits& limits = {});

// The same, from bytes already in memory (`name` is used in messages).
McapFile parse_mcap(std::string bytes, const std::string& name, const ReadLimits& limits = {});

}  // namespace ehs::recording::mcap
