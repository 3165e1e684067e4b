#pragma once
// Loop logic of ehs-recorder: every rig topic in, one MCAP message per
// sample out to a RunWriter, in arrival order, as the CDR bytes the sample
// travelled as. No DDS and no per-topic code; time is an argument.
//
// Fast DDS calls the handlers from several reception threads and the writer is
// not thread-safe, so every handler takes the one lock. A sample that cannot
// be written is counted, and the first error kept for the service to report;
// the recorder never throws into DDS.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

#include "recording/run_writer.h"

namespace ehs::services::recorder {

struct RecorderCounts {
  std::uint64_t messages = 0;  // written (buffered or flushed)
  std::uint64_t flushed = 0;   // handed to the kernel
  std::uint64_t failed = 0;    // could not be written
};

class RecorderNode {
 public:
  // `writer` must outlive the node.
  explicit RecorderNode(recording::RunWriter& writer);

  // One received sample of recording::kRigTopics[topic_index]: its CDR bytes,
  // when it arrived (log time) and when it says it was published (0 = unknown).
  void on_sample(std::size_t topic_index, std::uint64_t receive_ns, std::int64_t publish_ns,
                 std::string_view cdr);

  // Hands the open chunk to the kernel (the service's wall-clock timer, so a
  // stalled rig does not keep messages in memory). Errors are kept as above.
  void flush();
  // Flushes and closes the file (summary, footer); throws what the writer throws.
  void close();

  RecorderCounts counts() const;
  // Empty while nothing failed.
  std::string first_error() const;

 private:
  template <class F>
  void guarded(F&& write);

  recording::RunWriter& writer_;
  mutable std::mutex mu_;
  std::uint64_t failed_ = 0;
  std::string first_error_;
  bool closed_ = false;
};

}  // namespace ehs::services::recorder
