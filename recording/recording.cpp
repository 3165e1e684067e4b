#include "recording/recording.h"

#include <utility>

namespace ehs::recording {

Recording read_recording(const std::string& path) {
  RecordReader reader(path);
  Recording out;
  out.path = path;
  out.format_version = reader.format_version();
  out.header = reader.header();
  Record record;
  while (reader.next(record)) out.records.push_back(std::move(record));
  out.unknown_records = reader.unknown_records();
  out.truncated_tail = reader.truncated_tail();
  out.warning = reader.warning();
  return out;
}

}  // namespace ehs::recording
