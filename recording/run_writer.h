#pragma once
// Writes one recording (docs/recording.md): an MCAP file with a channel per
// rig topic (message encoding cdr, the ros2msg schema generated from
// idl/ehs_topics.idl), the run metadata and parameters as metadata records,
// the configuration text files as attachments, and the messages as the CDR
// bytes Fast DDS sends. Used by ehs-sim (typed messages) and ehs-recorder
// (the bytes of each received sample); not thread-safe.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "recording/cdr_codec.h"
#include "recording/mcap/mcap_writer.h"
#include "recording/rig_topics.h"
#include "recording/run_info.h"

namespace ehs::recording {

class RunWriter {
 public:
  // Creates the file and writes schemas, channels, metadata and attachments
  // (handed to the kernel at once). Throws RecordingError or
  // std::invalid_argument (flush policy).
  RunWriter(const std::string& path, RunInfo info, const ParameterSet& parameters,
            const std::vector<ConfigFile>& files, const mcap::WriterOptions& options = {});

  // Index of `topic` in kRigTopics; throws std::invalid_argument for a topic
  // that is not a rig topic.
  static std::size_t topic_index(std::string_view topic);

  // A message already serialised (the DDS sample's bytes).
  void write_serialized(std::size_t topic_index, std::uint64_t log_time_ns,
                        std::uint64_t publish_time_ns, std::string_view cdr);

  template <class M>
  void write(const M& m, std::uint64_t log_time_ns) {
    const std::int64_t published = own_publish_time_ns(m);
    write_serialized(index_of<M>(), log_time_ns,
                     published > 0 ? static_cast<std::uint64_t>(published) : log_time_ns,
                     to_cdr(m));
  }

  void flush() { mcap_.flush(); }
  void close() { mcap_.close(); }
  std::uint64_t messages_written() const { return mcap_.messages_written(); }
  std::uint64_t messages_flushed() const { return mcap_.messages_flushed(); }

 private:
  template <class M>
  static std::size_t index_of() {
    static const std::size_t i = topic_index(TopicOf<M>::topic);
    return i;
  }

  mcap::McapWriter mcap_;
  std::vector<std::uint16_t> channels_;  // by topic index
};

}  // namespace ehs::recording
