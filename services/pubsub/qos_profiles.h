#pragma once
// Names of the profiles in configs/qos/ehs_qos.xml and which topics use which.

namespace ehs::services {

enum class TopicKind {
  kLoop,     // sensor, filtered, request, command: best effort, deadline, liveliness
  kState,    // status, acks, timing stats, service state: reliable, transient local
  kCommand,  // mode commands: reliable, volatile
};

inline constexpr const char* kParticipantProfile = "ehs_participant";

inline const char* writer_profile(TopicKind k) {
  switch (k) {
    case TopicKind::kLoop: return "ehs_loop_writer";
    case TopicKind::kState: return "ehs_state_writer";
    case TopicKind::kCommand: return "ehs_command_writer";
  }
  return "";
}

inline const char* reader_profile(TopicKind k) {
  switch (k) {
    case TopicKind::kLoop: return "ehs_loop_reader";
    case TopicKind::kState: return "ehs_state_reader";
    case TopicKind::kCommand: return "ehs_command_reader";
  }
  return "";
}

}  // namespace ehs::services
