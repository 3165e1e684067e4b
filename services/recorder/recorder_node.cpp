#include "services/recorder/recorder_node.h"

#include <exception>

namespace ehs::services::recorder {

RecorderNode::RecorderNode(recording::RunWriter& writer) : writer_(writer) {}

template <class F>
void RecorderNode::guarded(F&& write) {
  std::lock_guard<std::mutex> lock(mu_);
  if (closed_) return;  // a sample arriving while the service stops
  try {
    write();
  } catch (const std::exception& e) {
    if (failed_++ == 0) first_error_ = e.what();
  }
}

void RecorderNode::on_sample(std::size_t topic_index, std::uint64_t receive_ns,
                             std::int64_t publish_ns, std::string_view cdr) {
  guarded([&] {
    // MCAP: publish time = log time when the message does not say.
    const std::uint64_t published = publish_ns > 0 ? static_cast<std::uint64_t>(publish_ns) : receive_ns;
    writer_.write_serialized(topic_index, receive_ns, published, cdr);
  });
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
  return {writer_.messages_written(), writer_.messages_flushed(), failed_};
}

std::string RecorderNode::first_error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return first_error_;
}

}  // namespace ehs::services::recorder
