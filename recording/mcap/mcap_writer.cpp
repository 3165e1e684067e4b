#include "recording/mcap/mcap_writer.h"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "recording/recording_error.h"

namespace ehs::recording::mcap {
namespace {

constexpr mode_t kFileMode = 0644;
// zstd level 3 (its default): ~10x on the rig's CDR at a few us per chunk.
constexpr int kZstdLevel = 3;
constexpr double kNsPerS = 1e9;

std::string summary_offset(Op group, std::uint64_t start, std::uint64_t length) {
  RecordBuilder b;
  b.u8(static_cast<std::uint8_t>(group));
  b.u64(start);
  b.u64(length);
  return frame(Op::kSummaryOffset, b.data());
}

}  // namespace

McapWriter::McapWriter(std::string path, WriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  options_.flush.validate();
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, kFileMode);
  if (fd_ < 0) {
    throw RecordingError(path_, 0, std::string("cannot create the file: ") + std::strerror(errno));
  }
  RecordBuilder h;
  h.str(options_.profile);
  h.str(options_.library);
  append(kMagic);
  append(frame(Op::kHeader, h.data()));
  try {
    write_out();
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
}

void McapWriter::check_open(const char* what) const {
  if (fd_ < 0) throw std::logic_error(std::string("McapWriter::") + what + " after close: " + path_);
}

void McapWriter::append(std::string_view bytes) {
  if (in_data_section_) data_crc_ = crc32(bytes, data_crc_);
  pending_.append(bytes);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  check_open("add_schema");
  if (schema_records_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error("McapWriter: too many schemas");
  }
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  RecordBuilder b;
  b.u16(id);
  b.str(name);
  b.str(encoding);
  b.str(data);  // u32 length + bytes
  schema_records_.push_back(frame(Op::kSchema, b.data()));
  close_chunk();  // keeps records in file order: nothing refers to it yet
  append(schema_records_.back());
  write_out();
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const StringMap& metadata) {
  check_open("add_channel");
  if (schema_id > schema_records_.size()) {
    throw std::invalid_argument("McapWriter::add_channel: unknown schema id " +
                                std::to_string(schema_id) + " for topic " + std::string(topic));
  }
  if (channel_records_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error("McapWriter: too many channels");
  }
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  RecordBuilder b;
  b.u16(id);
  b.u16(schema_id);
  b.str(topic);
  b.str(message_encoding);
  b.map(metadata);
  channel_records_.push_back(frame(Op::kChannel, b.data()));
  channel_sequence_.push_back(0);
  stats_.per_channel.push_back(0);
  close_chunk();
  append(channel_records_.back());
  write_out();
  return id;
}

void McapWriter::add_metadata(std::string_view name, const StringMap& entries) {
  check_open("add_metadata");
  close_chunk();
  RecordBuilder b;
  b.str(name);
  b.map(entries);
  const std::string record = frame(Op::kMetadata, b.data());
  RecordBuilder idx;
  idx.u64(offset());
  idx.u64(record.size());
  idx.str(name);
  metadata_index_records_.push_back(frame(Op::kMetadataIndex, idx.data()));
  append(record);
  ++stats_.metadata_count;
  write_out();
}

void McapWriter::add_attachment(std::string_view name, std::string_view media_type,
                                std::string_view data, std::uint64_t log_time_ns,
                                std::uint64_t create_time_ns) {
  check_open("add_attachment");
  close_chunk();
  RecordBuilder b;
  b.u64(log_time_ns);
  b.u64(create_time_ns);
  b.str(name);
  b.str(media_type);
  b.bytes64(data);
  b.u32(crc32(b.data()));  // CRC of every field before it
  const std::string record = frame(Op::kAttachment, b.data());
  RecordBuilder idx;
  idx.u64(offset());
  idx.u64(record.size());
  idx.u64(log_time_ns);
  idx.u64(create_time_ns);
  idx.u64(data.size());
  idx.str(name);
  idx.str(media_type);
  attachment_index_records_.push_back(frame(Op::kAttachmentIndex, idx.data()));
  append(record);
  ++stats_.attachment_count;
  write_out();
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::string_view data) {
  check_open("write");
  if (channel_id == 0 || channel_id > channel_records_.size()) {
    throw std::invalid_argument("McapWriter::write: unknown channel id " +
                                std::to_string(channel_id));
  }
  RecordBuilder b;
  b.u16(channel_id);
  b.u32(channel_sequence_[channel_id - 1]++);
  b.u64(log_time_ns);
  b.u64(publish_time_ns);
  b.raw(data);
  auto& idx = chunk_.index;
  auto it = std::find_if(idx.begin(), idx.end(), [&](const auto& e) { return e.first == channel_id; });
  if (it == idx.end()) it = idx.insert(idx.end(), {channel_id, {}});
  it->second.emplace_back(log_time_ns, chunk_.records.size());
  chunk_.records += frame(Op::kMessage, b.data());
  if (chunk_.messages == 0) {
    chunk_.start_time = chunk_.end_time = log_time_ns;
  } else {
    chunk_.start_time = std::min(chunk_.start_time, log_time_ns);
    chunk_.end_time = std::max(chunk_.end_time, log_time_ns);
  }
  ++chunk_.messages;
  if (stats_.message_count == 0) {
    stats_.start_time = stats_.end_time = log_time_ns;
  } else {
    stats_.start_time = std::min(stats_.start_time, log_time_ns);
    stats_.end_time = std::max(stats_.end_time, log_time_ns);
  }
  ++stats_.message_count;
  ++stats_.per_channel[channel_id - 1];

  const double span_s = static_cast<double>(chunk_.end_time - chunk_.start_time) / kNsPerS;
  if (chunk_.messages >= options_.flush.max_records || span_s >= options_.flush.max_sample_time_s) {
    flush();
  }
}

std::string McapWriter::compress(const std::string& raw) const {
  if (options_.compression == Compression::kNone) return raw;
  std::string out(ZSTD_compressBound(raw.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), kZstdLevel);
  if (ZSTD_isError(n)) {
    throw RecordingError(path_, offset(), std::string("zstd: ") + ZSTD_getErrorName(n));
  }
  out.resize(n);
  return out;
}

void McapWriter::close_chunk() {
  if (chunk_.messages == 0) return;
  const std::string data = compress(chunk_.records);
  RecordBuilder c;
  c.u64(chunk_.start_time);
  c.u64(chunk_.end_time);
  c.u64(chunk_.records.size());
  c.u32(crc32(chunk_.records));
  c.str(options_.compression == Compression::kZstd ? kCompressionZstd : kCompressionNone);
  c.bytes64(data);
  const std::string chunk = frame(Op::kChunk, c.data());

  ChunkIndexEntry e{chunk_.start_time, chunk_.end_time, offset(), chunk.size(), 0, {},
                    data.size(), chunk_.records.size()};
  append(chunk);
  const std::uint64_t indexes_start = offset();
  for (const auto& [channel, entries] : chunk_.index) {
    RecordBuilder m;
    m.u16(channel);
    RecordBuilder arr;
    for (const auto& [t, off] : entries) {
      arr.u64(t);
      arr.u64(off);
    }
    m.str(arr.data());  // u32 byte length + entries
    e.message_index_offsets.emplace_back(channel, offset());
    append(frame(Op::kMessageIndex, m.data()));
  }
  e.message_index_length = offset() - indexes_start;
  chunk_index_.push_back(std::move(e));
  ++stats_.chunk_count;
  chunk_ = OpenChunk{};
}

void McapWriter::write_out() {
  std::size_t done = 0;
  while (done < pending_.size()) {
    const ssize_t n = ::write(fd_, pending_.data() + done, pending_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      pending_.erase(0, done);  // a retry must not duplicate bytes
      bytes_written_ += done;
      throw RecordingError(path_, bytes_written_, std::string("write failed: ") + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  bytes_written_ += done;
  pending_.clear();
}

void McapWriter::flush() {
  if (fd_ < 0) return;
  close_chunk();
  write_out();
  messages_flushed_ = stats_.message_count;
  if (options_.flush.sync_to_disk && ::fsync(fd_) != 0) {
    throw RecordingError(path_, bytes_written_, std::string("fsync failed: ") + std::strerror(errno));
  }
}

void McapWriter::close() {
  if (fd_ < 0) return;
  try {
    close_chunk();
    RecordBuilder de;
    de.u32(data_crc_);
    append(frame(Op::kDataEnd, de.data()));
    in_data_section_ = false;

    // Summary: each group's start and length go to the summary offsets.
    const std::uint64_t summary_start = offset();
    std::vector<std::string> offsets;
    auto group = [&](Op op, const std::vector<std::string>& records) {
      if (records.empty()) return;
      const std::uint64_t start = offset();
      for (const auto& r : records) append(r);
      offsets.push_back(summary_offset(op, start, offset() - start));
    };
    group(Op::kSchema, schema_records_);
    group(Op::kChannel, channel_records_);
    {
      RecordBuilder s;
      s.u64(stats_.message_count);
      s.u16(static_cast<std::uint16_t>(schema_records_.size()));
      s.u32(static_cast<std::uint32_t>(channel_records_.size()));
      s.u32(stats_.attachment_count);
      s.u32(stats_.metadata_count);
      s.u32(stats_.chunk_count);
      s.u64(stats_.start_time);
      s.u64(stats_.end_time);
      RecordBuilder counts;
      for (std::size_t i = 0; i < stats_.per_channel.size(); ++i) {
        counts.u16(static_cast<std::uint16_t>(i + 1));
        counts.u64(stats_.per_channel[i]);
      }
      s.str(counts.data());
      group(Op::kStatistics, {frame(Op::kStatistics, s.data())});
    }
    std::vector<std::string> chunk_indexes;
    for (const auto& e : chunk_index_) {
      RecordBuilder ci;
      ci.u64(e.start_time);
      ci.u64(e.end_time);
      ci.u64(e.offset);
      ci.u64(e.length);
      RecordBuilder offs;
      for (const auto& [channel, off] : e.message_index_offsets) {
        offs.u16(channel);
        offs.u64(off);
      }
      ci.str(offs.data());
      ci.u64(e.message_index_length);
      ci.str(options_.compression == Compression::kZstd ? kCompressionZstd : kCompressionNone);
      ci.u64(e.compressed_size);
      ci.u64(e.uncompressed_size);
      chunk_indexes.push_back(frame(Op::kChunkIndex, ci.data()));
    }
    group(Op::kChunkIndex, chunk_indexes);
    group(Op::kAttachmentIndex, attachment_index_records_);
    group(Op::kMetadataIndex, metadata_index_records_);
    const std::uint64_t summary_offset_start = offset();
    for (const auto& o : offsets) append(o);

    // The summary CRC covers the summary, its offsets and the footer up to
    // (and including) summary_offset_start.
    RecordBuilder f;
    f.u8(static_cast<std::uint8_t>(Op::kFooter));
    f.u64(kFooterContentBytes);
    f.u64(summary_start);
    f.u64(summary_offset_start);
    const std::string_view summary(pending_.data() + (summary_start - bytes_written_),
                                   offset() - summary_start);
    f.u32(crc32(f.data(), crc32(summary)));
    append(f.data());
    append(kMagic);
    write_out();
    messages_flushed_ = stats_.message_count;
    if (options_.flush.sync_to_disk && ::fsync(fd_) != 0) {
      throw RecordingError(path_, bytes_written_, std::string("fsync failed: ") + std::strerror(errno));
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) {
    throw RecordingError(path_, bytes_written_, std::string("close failed: ") + std::strerror(errno));
  }
}

}  // namespace ehs::recording::mcap
