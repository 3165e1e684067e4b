#pragma once
// Writes one MCAP file (mcap_format.h): magic, header, schema and channel
// records, messages in chunks (zstd or uncompressed, each with its CRC-32 and
// followed by its message indexes), metadata and attachments, then at close
// the data-end record with the data section's CRC, the summary (schemas,
// channels, statistics, chunk/attachment/metadata indexes), the summary
// offsets and the footer with the summary CRC.
//
// Crash safety: a chunk is closed and handed to the kernel (write(2)) when the
// flush policy says so (FlushPolicy: messages per chunk, log-time span); a
// killed writer loses the open chunk only, and a reader recovers every chunk
// before it (mcap_reader.h). Schemas, channels, metadata and attachments are
// written outside chunks and handed to the kernel at once.
// Not thread-safe: one writer per file, used from one thread.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "recording/flush_policy.h"
#include "recording/mcap/mcap_format.h"

namespace ehs::recording::mcap {

enum class Compression { kNone, kZstd };

struct WriterOptions {
  Compression compression = Compression::kZstd;
  FlushPolicy flush;
  std::string profile;  // the header's profile ("" = none)
  std::string library = "ehs-rig recording/mcap";
};

class McapWriter {
 public:
  // Creates (or truncates) the file and writes magic and header. Throws
  // RecordingError (file, offset, what) when the file cannot be written and
  // std::invalid_argument for a bad flush policy.
  McapWriter(std::string path, WriterOptions options);
  ~McapWriter();  // close(); errors are lost, call close() to see them
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1 (schema id 0 means "no schema").
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const StringMap& metadata = {});
  void add_metadata(std::string_view name, const StringMap& entries);
  void add_attachment(std::string_view name, std::string_view media_type, std::string_view data,
                      std::uint64_t log_time_ns, std::uint64_t create_time_ns);

  // One message on a channel added before; sequence numbers count per channel.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);

  // Closes the open chunk and hands everything to the kernel (fsync if the
  // policy asks for it).
  void flush();
  // Flushes, writes data end, summary and footer, closes the file. Idempotent.
  void close();

  std::uint64_t messages_written() const { return stats_.message_count; }
  std::uint64_t messages_flushed() const { return messages_flushed_; }
  const std::string& path() const { return path_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time, end_time, offset, length, message_index_length;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
    std::uint64_t compressed_size, uncompressed_size;
  };
  struct OpenChunk {
    std::string records;  // uncompressed message records
    std::uint64_t start_time = 0, end_time = 0, messages = 0;
    // per channel: (log time, offset in `records`)
    std::vector<std::pair<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>>>
        index;
  };
  struct Statistics {
    std::uint64_t message_count = 0;
    std::uint32_t attachment_count = 0, metadata_count = 0, chunk_count = 0;
    std::uint64_t start_time = 0, end_time = 0;
    std::vector<std::uint64_t> per_channel;  // index = channel id - 1
  };

  void append(std::string_view bytes);  // to the pending buffer, data CRC
  void write_out();                     // pending buffer -> write(2)
  void close_chunk();
  std::string compress(const std::string& raw) const;
  std::uint64_t offset() const { return bytes_written_ + pending_.size(); }
  void check_open(const char* what) const;

  std::string path_;
  WriterOptions options_;
  int fd_ = -1;
  std::string pending_;
  std::uint64_t bytes_written_ = 0;
  std::uint32_t data_crc_ = 0;
  bool in_data_section_ = true;
  std::vector<std::string> schema_records_, channel_records_;
  std::vector<std::uint32_t> channel_sequence_;
  std::vector<ChunkIndexEntry> chunk_index_;
  std::vector<std::string> attachment_index_records_, metadata_index_records_;
  OpenChunk chunk_;
  Statistics stats_;
  std::uint64_t messages_flushed_ = 0;
};

}  // namespace ehs::recording::mcap
