#pragma once
// Any recorded topic as CSV or as JSON lines, decoded from its channel's own
// ros2msg schema (recording/ros2msg_decoder.h), so every field of every topic
// is exported without per-topic code. CSV: one row per message, columns
// log_time_ns, publish_time_ns, then the fields in schema order (nested as
// parent.field, arrays as name_i), doubles with 17 significant digits.

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>

#include "recording/run_recording.h"

namespace ehs::recording::report {

// "ehs/sensor_sample" or "sensor_sample"; throws std::invalid_argument naming
// the topics the recording has when it has no such channel.
const mcap::Channel& channel_named(const Recording& recording, std::string_view topic);

// Returns the number of data rows written (the header row is always written).
std::size_t write_csv(const Recording& recording, std::string_view topic, std::ostream& out);

// Every message of every channel, one JSON object per line, in file order:
// {"topic": T, "sequence": N, "log_time": NS, "publish_time": NS,
//  "fields": {"stamp.seq": 0, ...}} (NaN and Infinity as Python's json reads
// them). Returns the number of messages.
std::size_t write_json_lines(const Recording& recording, std::ostream& out);

}  // namespace ehs::recording::report
