#include "recording/run_writer.h"

#include <stdexcept>

#include "recording/topic_schemas.h"

namespace ehs::recording {

RunWriter::RunWriter(const std::string& path, RunInfo info, const ParameterSet& parameters,
                     const std::vector<ConfigFile>& files, const mcap::WriterOptions& options)
    : mcap_(path, options) {
  for (const RigTopic& t : kRigTopics) {
    const TopicSchema* s = schema_of(t.type);
    if (s == nullptr) {
      throw std::logic_error("no ros2msg schema for " + std::string(t.type) +
                             " (idl/ehs_topics.idl)");
    }
    const std::uint16_t schema = mcap_.add_schema(s->name, kSchemaEncoding, s->text);
    channels_.push_back(mcap_.add_channel(schema, t.topic, kMessageEncoding));
  }
  info.flush_max_records = options.flush.max_records;
  info.flush_max_sample_time_s = options.flush.max_sample_time_s;
  mcap_.add_metadata(kRunMetadata, to_metadata(info));
  mcap_.add_metadata(kParametersMetadata, to_metadata(parameters));
  for (const ConfigFile& f : files) {
    const auto t = static_cast<std::uint64_t>(info.start_time_unix_ns > 0 ? info.start_time_unix_ns : 0);
    mcap_.add_attachment(f.name, "text/plain", f.text, t, t);
  }
}

std::size_t RunWriter::topic_index(std::string_view topic) {
  for (std::size_t i = 0; i < kRigTopics.size(); ++i) {
    if (kRigTopics[i].topic == topic) return i;
  }
  throw std::invalid_argument("'" + std::string(topic) + "' is not a recorded rig topic");
}

void RunWriter::write_serialized(std::size_t topic_index, std::uint64_t log_time_ns,
                                 std::uint64_t publish_time_ns, std::string_view cdr) {
  mcap_.write(channels_.at(topic_index), log_time_ns, publish_time_ns, cdr);
}

}  // namespace ehs::recording
