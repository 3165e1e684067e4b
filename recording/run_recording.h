#pragma once
// A whole recording in memory (docs/recording.md), for reports and plots: the
// MCAP file, its run metadata, parameters and scenario, and each topic's
// messages decoded with the generated types of idl/ehs_topics.idl.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idl/ehs_config.pb.h"
#include "recording/cdr_codec.h"
#include "recording/mcap/mcap_reader.h"
#include "recording/recording_error.h"
#include "recording/rig_topics.h"
#include "recording/run_info.h"

namespace ehs::recording {

template <class M>
struct Decoded {
  M msg;
  std::uint64_t log_time_ns = 0;
  std::size_t index = 0;  // position among all messages of the file (file order)
};

struct Recording {
  std::string path;
  mcap::McapFile file;
  RunInfo info;
  ParameterSet parameters;
  std::optional<config::Scenario> scenario;  // the scenario.pbtxt attachment
  std::string warning;                       // the reader's (a lost tail)

  // Every message of M's topic in file order. Throws RecordingError when the
  // channel's schema is not this build's (another ehs_topics.idl) or a
  // message does not decode.
  template <class M>
  std::vector<Decoded<M>> all() const {
    std::vector<Decoded<M>> out;
    const mcap::Channel* c = checked_channel(TopicOf<M>::topic, TopicOf<M>::type);
    if (c == nullptr) return out;
    for (std::size_t i = 0; i < file.messages.size(); ++i) {
      const mcap::Message& m = file.messages[i];
      if (m.channel_id != c->id) continue;
      Decoded<M> d;
      if (!from_cdr(m.data, d.msg)) bad_message(i, c->topic, TopicOf<M>::type);
      d.log_time_ns = m.log_time_ns;
      d.index = i;
      out.push_back(std::move(d));
    }
    return out;
  }

  // The scenario, or RecordingError naming the file when it has none.
  const config::Scenario& required_scenario() const;

 private:
  const mcap::Channel* checked_channel(std::string_view topic, std::string_view type) const;
  [[noreturn]] void bad_message(std::size_t index, const std::string& topic,
                                std::string_view type) const;
};

// Throws RecordingError (file, offset, what) for anything but a lost tail,
// which is Recording::warning.
Recording read_recording(const std::string& path);

}  // namespace ehs::recording
