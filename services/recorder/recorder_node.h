#pragma once
// Loop logic of ehs-recorder: every rig topic in, one record per sample out
// to a RecordWriter, in arrival order. No DDS; time is an argument.
//
// Fast DDS calls the handlers from several reception threads and the writer is
// not thread-safe, so every handler takes the one lock. A sample that cannot
// be converted (a law id out of range) or written is counted, and the first
// error kept for the service to report; the recorder never throws into DDS.

#include <cstdint>
#include <mutex>
#include <string>

#include "idl/ehs_recording.pb.h"
#include "idl/ehs_topics.h"
#include "recording/record_writer.h"

namespace ehs::services::recorder {

struct RecorderCounts {
  std::uint64_t records = 0;  // written (buffered or flushed)
  std::uint64_t flushed = 0;  // handed to the kernel
  std::uint64_t failed = 0;   // could not be converted or written
};

class RecorderNode {
 public:
  // `writer` must outlive the node.
  explicit RecorderNode(recording::RecordWriter& writer);

  void on_sensor(const msg::SensorSample& m);
  void on_filtered(const msg::FilteredState& m);
  void on_request(const msg::ValveRequest& m);
  void on_command(const msg::ValveCommand& m);
  void on_status(const msg::SupervisorStatus& m);
  void on_mode_command(const msg::ModeCommand& m);
  void on_mode_ack(const msg::ModeAck& m);
  void on_timing(const msg::TimingStats& m);
  void on_service_state(const msg::ServiceState& m);

  // Hands the buffer to the kernel (the service's wall-clock timer, so a
  // stalled rig does not keep records in memory). Errors are kept as above.
  void flush();
  // Flushes and closes the file; throws what the writer throws.
  void close();

  RecorderCounts counts() const;
  // Empty while nothing failed.
  std::string first_error() const;
  // Newest plant time seen on a loop topic or the status, s (0 before any).
  double newest_sample_time_s() const;

 private:
  template <class F>
  void guarded(F&& make_and_write);
  void note_time(double t);

  recording::RecordWriter& writer_;
  mutable std::mutex mu_;
  double newest_t_ = 0;
  msg::SupervisorMode mode_ = msg::MODE_INIT;
  std::uint64_t failed_ = 0;
  std::string first_error_;
  bool closed_ = false;
};

}  // namespace ehs::services::recorder
