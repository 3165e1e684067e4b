#pragma once
// A whole recording in memory: the header and every complete data record, for
// tools that need random access (reports, plots). RecordReader streams instead.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idl/ehs_recording.pb.h"
#include "recording/record_reader.h"

namespace ehs::recording {

struct Recording {
  std::string path;
  std::uint16_t format_version = 0;
  Header header;
  std::vector<Record> records;  // file order, header excluded
  std::uint64_t unknown_records = 0;
  std::optional<TruncatedTail> truncated_tail;
  std::string warning;  // RecordReader::warning(): empty when the file is whole
};

// Throws RecordingError (file, offset, what) for anything but a truncated tail.
Recording read_recording(const std::string& path);

}  // namespace ehs::recording
