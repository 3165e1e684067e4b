#include "recording/record_reader.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "recording/record_format.h"
#include "recording/record_kind.h"
#include "recording/recording_error.h"

namespace ehs::recording {
namespace {
constexpr std::size_t kReadChunkBytes = 64 * 1024;
constexpr unsigned kVarintPayloadBits = 7;
constexpr std::uint64_t kVarintPayloadMask = 0x7F;
constexpr int kVarintContinue = 0x80;
constexpr int kEof = -1;

std::string hex_bytes(const std::string& bytes) {
  std::string out;
  for (const char c : bytes) {
    std::array<char, 4> buf{};
    std::snprintf(buf.data(), buf.size(), "%02x ", static_cast<unsigned char>(c));
    out += buf.data();
  }
  if (!out.empty()) out.pop_back();
  return out;
}

std::string format_seconds(double s) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%g", s);
  return buf.data();
}

std::string hex32(std::uint32_t v) {
  std::array<char, 16> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%08x", v);
  return buf.data();
}
}  // namespace

// Buffered sequential reads from a file descriptor, tracking the byte offset.
class RecordReader::Bytes {
 public:
  explicit Bytes(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw RecordingError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  ~Bytes() { ::close(fd_); }
  Bytes(const Bytes&) = delete;
  Bytes& operator=(const Bytes&) = delete;
  Bytes(Bytes&&) = delete;
  Bytes& operator=(Bytes&&) = delete;

  std::uint64_t offset() const { return offset_; }

  int get() {
    if (pos_ == end_ && !fill()) return kEof;
    ++offset_;
    return static_cast<unsigned char>(chunk_[pos_++]);
  }

  // Appends up to n bytes to out; fewer only at the end of the file.
  std::size_t read(std::size_t n, std::string& out) {
    std::size_t got = 0;
    while (got < n) {
      if (pos_ == end_ && !fill()) break;
      const std::size_t take = std::min(n - got, end_ - pos_);
      out.append(chunk_.data() + pos_, take);
      pos_ += take;
      got += take;
    }
    offset_ += got;
    return got;
  }

  // Reads to the end of the file, returning how many bytes were there.
  std::uint64_t skip_to_end() {
    std::uint64_t skipped = end_ - pos_;
    pos_ = end_;
    while (fill()) {
      skipped += end_;
      pos_ = end_;
    }
    offset_ += skipped;
    return skipped;
  }

 private:
  bool fill() {
    for (;;) {
      const ssize_t n = ::read(fd_, chunk_.data(), chunk_.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        throw RecordingError(path_, offset_, std::string("cannot read: ") + std::strerror(errno));
      }
      pos_ = 0;
      end_ = static_cast<std::size_t>(n);
      return n > 0;
    }
  }

  std::string path_;
  int fd_ = -1;
  std::array<char, kReadChunkBytes> chunk_{};
  std::size_t pos_ = 0;
  std::size_t end_ = 0;
  std::uint64_t offset_ = 0;
};

RecordReader::RecordReader(std::string path)
    : path_(std::move(path)), bytes_(std::make_unique<Bytes>(path_)) {
  read_preamble();
  read_header();
}

RecordReader::~RecordReader() = default;
RecordReader::RecordReader(RecordReader&&) noexcept = default;
RecordReader& RecordReader::operator=(RecordReader&&) noexcept = default;

void RecordReader::read_preamble() {
  std::string pre;
  const std::size_t got = bytes_->read(format::kPreambleBytes, pre);
  if (got == 0) {
    throw RecordingError(path_, 0,
                         "empty file (0 bytes): not a recording, or its writer died before "
                         "writing the header");
  }
  const std::string magic(format::kMagic.data(), format::kMagic.size());
  const std::size_t compared = std::min(got, magic.size());
  if (pre.compare(0, compared, magic, 0, compared) != 0) {
    throw RecordingError(path_, 0,
                         "not an EHS recording: the file starts with bytes [" +
                             hex_bytes(pre.substr(0, compared)) + "], expected '" + magic + "'");
  }
  if (got < format::kPreambleBytes) {
    throw RecordingError(path_, 0,
                         "file ends inside the preamble (" + std::to_string(got) + " of " +
                             std::to_string(format::kPreambleBytes) +
                             " bytes): its writer died before writing the header");
  }
  const auto lo = static_cast<unsigned char>(pre[magic.size()]);
  const auto hi = static_cast<unsigned char>(pre[magic.size() + 1]);
  format_version_ = static_cast<std::uint16_t>(lo | (hi << 8));
  if (format_version_ != format::kVersion) {
    throw RecordingError(path_, magic.size(),
                         "recording format version " + std::to_string(format_version_) +
                             " is not supported (this build reads version " +
                             std::to_string(format::kVersion) + ")");
  }
}

void RecordReader::read_header() {
  Record record;
  const std::uint64_t start = bytes_->offset();
  switch (read_frame(record)) {
    case Frame::kEnd:
      throw RecordingError(path_, start, "no header record: the file ends after the preamble");
    case Frame::kTruncated:
      throw RecordingError(path_, start,
                           "the header record is incomplete (" + tail_->detail +
                               "): its writer died before the header reached the file");
    case Frame::kRecord: break;
  }
  if (record.kind_case() != Record::kHeader) {
    throw RecordingError(path_, start,
                         "the first record is a '" + std::string(kind_name(record)) +
                             "' record, expected the header");
  }
  header_ = std::move(*record.mutable_header());
}

RecordReader::Frame RecordReader::read_frame(Record& record) {
  const std::uint64_t start = bytes_->offset();
  auto truncated = [&](std::string detail) {
    bytes_->skip_to_end();
    tail_ = TruncatedTail{start, bytes_->offset() - start, std::move(detail)};
    return Frame::kTruncated;
  };

  std::uint64_t length = 0;
  std::size_t prefix_bytes = 0;
  for (;;) {
    const int b = bytes_->get();
    if (b == kEof) {
      if (prefix_bytes == 0) return Frame::kEnd;
      return truncated("length prefix incomplete after " + std::to_string(prefix_bytes) +
                       (prefix_bytes == 1 ? " byte" : " bytes"));
    }
    length |= (static_cast<std::uint64_t>(b) & kVarintPayloadMask)
              << (kVarintPayloadBits * prefix_bytes);
    ++prefix_bytes;
    if ((b & kVarintContinue) == 0) break;
    if (prefix_bytes == format::kMaxVarintBytes) {
      throw RecordingError(path_, start,
                           "corrupt length prefix: longer than " +
                               std::to_string(format::kMaxVarintBytes) + " bytes");
    }
  }
  if (length == 0) throw RecordingError(path_, start, "corrupt record: zero length");
  if (length > format::kMaxRecordBytes) {
    throw RecordingError(path_, start,
                         "corrupt length prefix: " + std::to_string(length) +
                             " bytes exceeds the record limit of " +
                             std::to_string(format::kMaxRecordBytes));
  }

  std::string payload;
  const auto want = static_cast<std::size_t>(length);
  const std::size_t got = bytes_->read(want, payload);
  if (got < want) {
    return truncated("payload incomplete: " + std::to_string(got) + " of " +
                     std::to_string(want) + " bytes");
  }
  std::string crc_bytes;
  const std::size_t crc_got = bytes_->read(format::kCrcBytes, crc_bytes);
  if (crc_got < format::kCrcBytes) {
    return truncated("checksum incomplete: " + std::to_string(crc_got) + " of " +
                     std::to_string(format::kCrcBytes) + " bytes");
  }
  const std::uint32_t stored =
      format::read_le32(reinterpret_cast<const unsigned char*>(crc_bytes.data()));
  const std::uint32_t computed = format::crc32(payload);
  if (stored != computed) {
    throw RecordingError(path_, start,
                         "corrupt record of " + std::to_string(length) +
                             " bytes: CRC mismatch (stored " + hex32(stored) + ", computed " +
                             hex32(computed) + ")");
  }
  if (!record.ParseFromString(payload)) {
    throw RecordingError(path_, start,
                         "record of " + std::to_string(length) +
                             " bytes has a valid CRC but does not parse as ehs.recording.Record "
                             "(written by a broken writer?)");
  }
  return Frame::kRecord;
}

bool RecordReader::next(Record& record) {
  while (!at_end_) {
    const std::uint64_t start = bytes_->offset();
    record.Clear();
    switch (read_frame(record)) {
      case Frame::kEnd:
      case Frame::kTruncated: at_end_ = true; return false;
      case Frame::kRecord: break;
    }
    if (record.kind_case() == Record::kHeader) {
      throw RecordingError(path_, start,
                           "a second header record: the file is corrupt or two recordings "
                           "were concatenated");
    }
    if (record.kind_case() == Record::KIND_NOT_SET) {
      ++unknown_records_;
      continue;
    }
    ++records_read_;
    return true;
  }
  return false;
}

std::string RecordReader::warning() const {
  std::string w;
  if (tail_) {
    w = path_ + ": truncated tail: " + std::to_string(tail_->discarded_bytes) +
        " bytes from offset " + std::to_string(tail_->offset) + " discarded (" + tail_->detail +
        "); the " + std::to_string(records_read_) +
        " records before it are intact. The writer probably died mid-write";
    if (header_.has_flush_max_records()) {
      w += "; it flushed every " + std::to_string(header_.flush_max_records()) + " records or " +
           format_seconds(header_.flush_max_sample_time_s()) +
           " s of sample time, so at most that many records after these are lost";
    }
    w += ".";
  }
  if (unknown_records_ > 0) {
    if (!w.empty()) w += "\n";
    w += path_ + ": " + std::to_string(unknown_records_) +
         " records of a kind this build does not know were skipped (written by a newer "
         "version?).";
  }
  return w;
}

}  // namespace ehs::recording
