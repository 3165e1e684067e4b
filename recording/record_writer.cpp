#include "recording/record_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "recording/record_format.h"
#include "recording/record_kind.h"
#include "recording/recording_error.h"

namespace ehs::recording {
namespace {
constexpr mode_t kFileMode = 0644;
}  // namespace

RecordWriter::RecordWriter(std::string path, Header header, FlushPolicy policy)
    : path_(std::move(path)), policy_(policy) {
  policy_.validate();
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, kFileMode);
  if (fd_ < 0) {
    throw RecordingError(path_, 0, std::string("cannot create the file: ") + std::strerror(errno));
  }
  header.set_flush_max_records(policy_.max_records);
  header.set_flush_max_sample_time_s(policy_.max_sample_time_s);
  Record record;
  *record.mutable_header() = std::move(header);
  format::append_preamble(buffer_);
  try {
    append(record);
    flush();
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

RecordWriter::~RecordWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
}

void RecordWriter::write(const Record& record) {
  if (fd_ < 0) throw std::logic_error("RecordWriter::write after close: " + path_);
  if (record.kind_case() == Record::kHeader) {
    throw std::invalid_argument("RecordWriter::write: the header is written once, at construction");
  }
  if (record.kind_case() == Record::KIND_NOT_SET) {
    throw std::invalid_argument("RecordWriter::write: record holds no kind");
  }
  append(record);
  ++records_written_;
  ++buffered_records_;

  bool due = buffered_records_ >= policy_.max_records;
  const std::optional<double> t = sample_time_s(record);
  if (t && std::isfinite(*t)) {
    if (!first_buffered_t_) first_buffered_t_ = *t;
    due = due || (*t - *first_buffered_t_ >= policy_.max_sample_time_s);
  }
  if (due) flush();
}

void RecordWriter::append(const Record& record) {
  std::string payload;
  if (!record.SerializeToString(&payload)) {
    throw RecordingError(path_, bytes_flushed_ + buffer_.size(),
                         std::string("cannot serialize a '") + std::string(kind_name(record)) +
                             "' record");
  }
  if (payload.size() > format::kMaxRecordBytes) {
    throw RecordingError(path_, bytes_flushed_ + buffer_.size(),
                         "a '" + std::string(kind_name(record)) + "' record of " +
                             std::to_string(payload.size()) + " bytes exceeds the limit of " +
                             std::to_string(format::kMaxRecordBytes) + " bytes");
  }
  format::append_frame(payload, buffer_);
}

void RecordWriter::flush() {
  if (fd_ < 0) return;
  write_buffer();
  buffered_records_ = 0;
  first_buffered_t_.reset();
  if (policy_.sync_to_disk && ::fsync(fd_) != 0) {
    throw RecordingError(path_, bytes_flushed_, std::string("fsync failed: ") + std::strerror(errno));
  }
}

void RecordWriter::write_buffer() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      // Keep what was not written, so a retry does not duplicate bytes.
      buffer_.erase(0, done);
      bytes_flushed_ += done;
      throw RecordingError(path_, bytes_flushed_, std::string("write failed: ") + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  bytes_flushed_ += done;
  buffer_.clear();
}

void RecordWriter::close() {
  if (fd_ < 0) return;
  try {
    flush();
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) {
    throw RecordingError(path_, bytes_flushed_, std::string("close failed: ") + std::strerror(errno));
  }
}

}  // namespace ehs::recording
