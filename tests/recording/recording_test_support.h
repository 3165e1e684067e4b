#pragma once
// Shared helpers of the recording tests: a scratch directory, raw file access,
// and records with every field set (by reflection, so a field added to the
// schema is covered without touching the tests).

#include <cstdint>
#include <string>
#include <vector>

#include "idl/ehs_recording.pb.h"

namespace ehs::recording::testing {

// A fresh directory under $TMPDIR, removed with its contents on destruction.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ScratchDir(ScratchDir&&) = delete;
  ScratchDir& operator=(ScratchDir&&) = delete;

  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string read_bytes(const std::string& path);
void write_bytes(const std::string& path, const std::string& bytes);

// Sets every field of `message` (recursively) to a value derived from `seed`,
// different from the field's default; repeated fields get `repeated_count`
// entries. Within a oneof only the last member stays set.
void fill_all_fields(google::protobuf::Message& message, std::uint64_t seed, int repeated_count = 9);

// One Record per member of the Record oneof except the header, every field set.
std::vector<Record> one_of_each_kind(std::uint64_t seed);

// A header with every field set (flush limits included).
Header full_header(std::uint64_t seed);

// Sensor records at t = k * dt, seq = k.
std::vector<Record> sensor_records(std::size_t count, double dt);

}  // namespace ehs::recording::testing
