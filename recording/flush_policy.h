#pragma once
// When RecordWriter hands its buffer to the kernel: after max_records records
// or once the buffered records span max_sample_time_s of plant time, whichever
// comes first. Data handed to the kernel survives a kill -9 of the writer, so
// a killed writer loses fewer than max_records records and less than
// max_sample_time_s of sample time (docs/recording.md gives the exact bound).
// sync_to_disk adds an fsync per flush, which only matters for power loss.

#include <cstdint>

namespace ehs::recording {

struct FlushPolicy {
  // At 1 kHz a rig writes about five records per sample (sensor, filtered,
  // request, command, truth): 100 ms is ~500 records, i.e. ten write() calls
  // per second, negligible next to the loop.
  static constexpr std::uint32_t kDefaultMaxRecords = 1000;
  static constexpr double kDefaultMaxSampleTimeS = 0.1;

  std::uint32_t max_records = kDefaultMaxRecords;
  double max_sample_time_s = kDefaultMaxSampleTimeS;
  bool sync_to_disk = false;

  // Throws std::invalid_argument naming the field and the value when
  // max_records is 0 or max_sample_time_s is not a positive finite number.
  void validate() const;
};

}  // namespace ehs::recording
