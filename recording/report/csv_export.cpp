#include "recording/report/csv_export.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "recording/ros2msg_decoder.h"

namespace ehs::recording::report {
namespace {

// Quotes a string cell when it holds a separator, a quote or a line break (RFC 4180).
std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += b;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_value(const FieldValue& v) {
  if (const auto* d = std::get_if<double>(&v)) {
    if (std::isnan(*d)) return "NaN";
    if (std::isinf(*d)) return *d > 0 ? "Infinity" : "-Infinity";
    // A double stays a double in JSON ("1.0", "-0.0"), so a reader can check its type.
    std::string t = to_text(v);
    if (t.find_first_of(".e") == std::string::npos) t += ".0";
    return t;
  }
  if (const auto* s = std::get_if<std::string>(&v)) return json_string(*s);
  return to_text(v);
}

Ros2MsgDecoder decoder_of(const Recording& r, const mcap::Channel& c) {
  const auto s = r.file.schemas.find(c.schema_id);
  if (s == r.file.schemas.end() || s->second.encoding != "ros2msg" || c.message_encoding != "cdr") {
    throw RecordingError(r.path, 0, "channel " + c.topic + " is not cdr with a ros2msg schema");
  }
  try {
    return Ros2MsgDecoder(s->second.data);
  } catch (const std::invalid_argument& e) {
    throw RecordingError(r.path, 0, "channel " + c.topic + ": " + e.what());
  }
}

std::vector<DecodedField> decode(const Recording& r, const Ros2MsgDecoder& d,
                                 const mcap::Channel& c, std::size_t index) {
  try {
    return d.decode(r.file.messages[index].data);
  } catch (const std::runtime_error& e) {
    throw RecordingError(r.path, 0, "message " + std::to_string(index) + " (" + c.topic +
                                        "): " + e.what());
  }
}

}  // namespace

const mcap::Channel& channel_named(const Recording& recording, std::string_view topic) {
  std::string known;
  for (const auto& [id, c] : recording.file.channels) {
    if (c.topic == topic || c.topic == "ehs/" + std::string(topic)) return c;
    known += (known.empty() ? "" : ", ") + c.topic;
  }
  throw std::invalid_argument("unknown topic '" + std::string(topic) + "'; the recording has " +
                              (known.empty() ? std::string("no channels") : known));
}

std::size_t write_csv(const Recording& recording, std::string_view topic, std::ostream& out) {
  const mcap::Channel& c = channel_named(recording, topic);
  const Ros2MsgDecoder d = decoder_of(recording, c);
  out << "log_time_ns,publish_time_ns";
  for (const auto& n : d.field_names()) out << ',' << n;
  out << "\n";
  std::size_t rows = 0;
  for (std::size_t i = 0; i < recording.file.messages.size(); ++i) {
    const mcap::Message& m = recording.file.messages[i];
    if (m.channel_id != c.id) continue;
    out << m.log_time_ns << ',' << m.publish_time_ns;
    for (const auto& f : decode(recording, d, c, i)) out << ',' << quoted(to_text(f.value));
    out << "\n";
    ++rows;
  }
  return rows;
}

std::size_t write_json_lines(const Recording& recording, std::ostream& out) {
  std::map<std::uint16_t, std::unique_ptr<Ros2MsgDecoder>> decoders;
  for (const auto& [id, c] : recording.file.channels) {
    decoders.emplace(id, std::make_unique<Ros2MsgDecoder>(decoder_of(recording, c)));
  }
  for (std::size_t i = 0; i < recording.file.messages.size(); ++i) {
    const mcap::Message& m = recording.file.messages[i];
    const mcap::Channel& c = *recording.file.channel(m.channel_id);
    out << "{\"topic\": " << json_string(c.topic) << ", \"sequence\": " << m.sequence
        << ", \"log_time\": " << m.log_time_ns << ", \"publish_time\": " << m.publish_time_ns
        << ", \"fields\": {";
    bool first = true;
    for (const auto& f : decode(recording, *decoders.at(m.channel_id), c, i)) {
      out << (first ? "" : ", ") << json_string(f.name) << ": " << json_value(f.value);
      first = false;
    }
    out << "}}\n";
  }
  return recording.file.messages.size();
}

}  // namespace ehs::recording::report
