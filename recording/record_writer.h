#pragma once
// Writes a recording: the preamble and the Header at construction, then one
// framed Record per write(), buffered and handed to the kernel according to a
// FlushPolicy so a writer killed with -9 loses only a bounded tail.
//
// Not thread-safe: one writer per file, called from one thread.

#include <cstdint>
#include <optional>
#include <string>

#include "idl/ehs_recording.pb.h"
#include "recording/flush_policy.h"

namespace ehs::recording {

class RecordWriter {
 public:
  // Creates or truncates `path`, writes the preamble and `header` (with the
  // policy's limits filled in) and flushes them at once, so the file is a
  // valid recording with no data from the start. Throws RecordingError if the
  // file cannot be created or written, std::invalid_argument for a bad policy.
  RecordWriter(std::string path, Header header, FlushPolicy policy = {});
  // Flushes and closes; an error here is lost, so call close() to see it.
  ~RecordWriter();

  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  RecordWriter(RecordWriter&&) = delete;
  RecordWriter& operator=(RecordWriter&&) = delete;

  // Appends one data record (any kind but the header), then flushes if the
  // policy says so. Throws std::invalid_argument for a header or an empty
  // record, RecordingError for a record above the size limit or a failed write,
  // std::logic_error after close().
  void write(const Record& record);

  // Hands every buffered record to the kernel (and fsyncs if the policy asks).
  void flush();

  // Flushes and closes the file. Further write() calls throw.
  void close();

  const std::string& path() const { return path_; }
  const FlushPolicy& policy() const { return policy_; }
  // Data records accepted by write(), and how many of them are in the kernel.
  std::uint64_t records_written() const { return records_written_; }
  std::uint64_t records_flushed() const { return records_written_ - buffered_records_; }
  // Bytes handed to the kernel so far (the file size after a kill -9).
  std::uint64_t bytes_flushed() const { return bytes_flushed_; }

 private:
  void append(const Record& record);
  void write_buffer();

  std::string path_;
  FlushPolicy policy_;
  int fd_ = -1;
  std::string buffer_;
  std::uint64_t records_written_ = 0;
  std::uint64_t buffered_records_ = 0;
  std::uint64_t bytes_flushed_ = 0;
  std::optional<double> first_buffered_t_;
};

}  // namespace ehs::recording
