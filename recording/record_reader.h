#pragma once
// Reads a recording one record at a time (a 20 s rig run is ~10^5 records;
// this never needs them all in memory).
//
// Construction checks the preamble and reads the Header; next() then returns
// every complete, checksummed record in file order. A file that ends inside a
// record (a writer killed mid-write) is not an error: next() returns false and
// truncated_tail() says where the incomplete record starts and how many bytes
// were discarded. Everything else is a RecordingError naming the file, the
// offset of the record at fault and what is wrong: unreadable file, empty file,
// bad magic or version, missing header, bad length prefix, CRC mismatch,
// a payload that does not parse, a second header.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "idl/ehs_recording.pb.h"

namespace ehs::recording {

struct TruncatedTail {
  std::uint64_t offset = 0;           // start of the incomplete record
  std::uint64_t discarded_bytes = 0;  // from offset to the end of the file
  std::string detail;                 // which part is incomplete
};

class RecordReader {
 public:
  explicit RecordReader(std::string path);
  ~RecordReader();

  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;
  RecordReader(RecordReader&&) noexcept;
  RecordReader& operator=(RecordReader&&) noexcept;

  const std::string& path() const { return path_; }
  std::uint16_t format_version() const { return format_version_; }
  const Header& header() const { return header_; }

  // Fills `record` with the next data record and returns true; false at the
  // end of the file, clean or truncated. Records of a kind this build does not
  // know (a newer writer) are skipped and counted.
  bool next(Record& record);

  std::uint64_t records_read() const { return records_read_; }
  std::uint64_t unknown_records() const { return unknown_records_; }
  // Set once next() has met an incomplete final record.
  const std::optional<TruncatedTail>& truncated_tail() const { return tail_; }
  // A message for the user about the tail and skipped records; empty if none.
  std::string warning() const;

 private:
  class Bytes;
  enum class Frame { kRecord, kEnd, kTruncated };
  Frame read_frame(Record& record);
  void read_preamble();
  void read_header();

  std::string path_;
  std::unique_ptr<Bytes> bytes_;
  std::uint16_t format_version_ = 0;
  Header header_;
  std::uint64_t records_read_ = 0;
  std::uint64_t unknown_records_ = 0;
  std::optional<TruncatedTail> tail_;
  bool at_end_ = false;
};

}  // namespace ehs::recording
