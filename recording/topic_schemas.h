#pragma once
// The ros2msg schema of every struct of idl/ehs_topics.idl, generated at build
// time by idl/idl_to_ros2msg.py (never committed): the text an MCAP channel
// carries so Foxglove, PlotJuggler and mcap-ros2-support decode its CDR.

#include <string_view>
#include <vector>

namespace ehs::recording {

struct TopicSchema {
  const char* type;  // IDL struct name, "SensorSample"
  const char* name;  // schema name, "ehs_msgs/msg/SensorSample"
  const char* text;  // ros2msg, nested structs after the 80 '=' separator
};

inline constexpr const char* kSchemaEncoding = "ros2msg";
inline constexpr const char* kMessageEncoding = "cdr";

const std::vector<TopicSchema>& topic_schemas();

// nullptr when the IDL has no such struct.
inline const TopicSchema* schema_of(std::string_view type) {
  for (const auto& s : topic_schemas()) {
    if (type == s.type) return &s;
  }
  return nullptr;
}

}  // namespace ehs::recording
