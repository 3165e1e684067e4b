#include "services/recorder/recorder_node.h"

#include <exception>

#include "recording/record_convert.h"
#include "services/recorder/topic_records.h"

namespace ehs::services::recorder {

RecorderNode::RecorderNode(recording::RecordWriter& writer) : writer_(writer) {}

template <class F>
void RecorderNode::guarded(F&& make_and_write) {
  std::lock_guard<std::mutex> lock(mu_);
  if (closed_) return;  // a sample arriving while the service stops
  try {
    make_and_write();
  } catch (const std::exception& e) {
    if (failed_++ == 0) first_error_ = e.what();
  }
}

void RecorderNode::note_time(double t) {
  if (t > newest_t_) newest_t_ = t;
}

void RecorderNode::on_sensor(const msg::SensorSample& m) {
  guarded([&] {
    note_time(m.stamp().sample_time_s());
    writer_.write(recording::make_record(to_record(m)));
  });
}

void RecorderNode::on_filtered(const msg::FilteredState& m) {
  guarded([&] {
    note_time(m.stamp().sample_time_s());
    writer_.write(recording::make_record(to_record(m)));
  });
}

void RecorderNode::on_request(const msg::ValveRequest& m) {
  guarded([&] {
    note_time(m.stamp().sample_time_s());
    writer_.write(recording::make_record(to_record(m)));
  });
}

void RecorderNode::on_command(const msg::ValveCommand& m) {
  guarded([&] {
    note_time(m.stamp().sample_time_s());
    writer_.write(recording::make_record(to_record(m, mode_)));
  });
}

void RecorderNode::on_status(const msg::SupervisorStatus& m) {
  guarded([&] {
    note_time(m.last_sample_time_s());
    mode_ = m.mode();
    writer_.write(recording::make_record(to_record(m)));
  });
}

void RecorderNode::on_mode_command(const msg::ModeCommand& m) {
  guarded([&] { writer_.write(recording::make_record(to_record(m, newest_t_))); });
}

void RecorderNode::on_mode_ack(const msg::ModeAck& m) {
  guarded([&] { writer_.write(recording::make_record(to_record(m, newest_t_))); });
}

void RecorderNode::on_timing(const msg::TimingStats& m) {
  guarded([&] { writer_.write(recording::make_record(to_record(m, newest_t_))); });
}

void RecorderNode::on_service_state(const msg::ServiceState& m) {
  guarded([&] { writer_.write(recording::make_record(to_record(m, newest_t_))); });
}

void RecorderNode::flush() {
  guarded([&] { writer_.flush(); });
}

void RecorderNode::close() {
  std::lock_guard<std::mutex> lock(mu_);
  if (closed_) return;
  closed_ = true;
  writer_.close();
}

RecorderCounts RecorderNode::counts() const {
  std::lock_guard<std::mutex> lock(mu_);
  return {writer_.records_written(), writer_.records_flushed(), failed_};
}

std::string RecorderNode::first_error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return first_error_;
}

double RecorderNode::newest_sample_time_s() const {
  std::lock_guard<std::mutex> lock(mu_);
  return newest_t_;
}

}  // namespace ehs::services::recorder
