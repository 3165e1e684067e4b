#include "recording/run_recording.h"

#include <google/protobuf/text_format.h>

#include "recording/topic_schemas.h"

namespace ehs::recording {

const mcap::Channel* Recording::checked_channel(std::string_view topic,
                                                std::string_view type) const {
  const mcap::Channel* c = file.channel_by_topic(topic);
  if (c == nullptr) return nullptr;
  const TopicSchema* ours = schema_of(type);
  const auto s = file.schemas.find(c->schema_id);
  if (c->message_encoding != kMessageEncoding || s == file.schemas.end() || ours == nullptr ||
      s->second.name != ours->name || s->second.data != ours->text) {
    throw RecordingError(path, 0,
                         "channel " + c->topic + " is not this build's " + std::string(type) +
                             " (message encoding '" + c->message_encoding + "', schema '" +
                             (s == file.schemas.end() ? std::string("none") : s->second.name) +
                             "'): recorded with another idl/ehs_topics.idl?");
  }
  return c;
}

void Recording::bad_message(std::size_t index, const std::string& topic,
                            std::string_view type) const {
  throw RecordingError(path, 0,
                       "message " + std::to_string(index) + " (" + topic + ") is not a valid " +
                           std::string(type) + " in CDR");
}

const config::Scenario& Recording::required_scenario() const {
  if (!scenario) {
    throw RecordingError(path, 0, std::string("no ") + kScenarioAttachment +
                                      " attachment: the recording does not say which scenario ran");
  }
  return *scenario;
}

Recording read_recording(const std::string& path) {
  Recording r;
  r.path = path;
  r.file = mcap::read_mcap(path);
  r.warning = r.file.warning;
  if (const mcap::Metadata* m = r.file.metadata_named(kRunMetadata)) r.info = run_info_from(m->entries);
  if (const mcap::Metadata* m = r.file.metadata_named(kParametersMetadata)) {
    r.parameters = parameters_from(m->entries);
  }
  if (const mcap::Attachment* a = r.file.attachment_named(kScenarioAttachment)) {
    config::Scenario s;
    if (!google::protobuf::TextFormat::ParseFromString(a->data, &s)) {
      throw RecordingError(path, 0, std::string("the ") + kScenarioAttachment +
                                        " attachment is not an ehs.config.Scenario");
    }
    r.scenario = std::move(s);
  }
  return r;
}

}  // namespace ehs::recording
