#pragma once
// Names of the profiles in configs/qos/ehs_qos.xml and which topics use which.

#include "idl/ehs_rig.pb.h"

namespace ehs::services {

enum class TopicKind {
  kLoop,         // sensor, filtered, command: best effort, deadline, AUTOMATIC liveliness
                 // (deadline offered and lease in real time; in lockstep only if asked)
  // The valve request: as kLoop but MANUAL_BY_PARTICIPANT liveliness. Fast DDS
  // 2.9.1 lets any alive writer of one liveliness kind keep every reader of
  // that kind in a participant alive (eProsima/Fast-DDS#4373, fixed after
  // 2.9): the supervisor reads the plant's sensor samples too, so with one
  // kind for both it would never see a dead controller before its participant
  // lease. A kind of its own makes the request's liveliness the controller's.
  kLoopRequest,
  kState,    // status, acks, timing stats, service state: reliable, transient local
  kCommand,  // mode commands: reliable, volatile
};

inline constexpr const char* kParticipantProfile = "ehs_participant";

// Whether the loop writers offer the DDS deadline: in real time
// unless switched off (RigTiming.realtime_deadline), in lockstep only if
// asked (RigTiming.lockstep_deadline says why).
inline bool loop_deadline_applies(const config::RigConfig& rig) {
  return rig.clock() == config::RigConfig::REAL_TIME ? rig.timing().realtime_deadline()
                                                      : rig.timing().lockstep_deadline();
}

// Whether the loop services' readers request the deadline their writers offer
// (RigTiming.loop_readers_request_deadline says why not by default).
inline bool loop_deadline_requested(const config::RigConfig& rig) {
  return loop_deadline_applies(rig) && rig.timing().loop_readers_request_deadline();
}

// Whether the loop topics offer and request a finite liveliness lease: always
// in real time, in lockstep only if asked (RigTiming.lockstep_liveliness says why).
inline bool loop_liveliness_applies(const config::RigConfig& rig) {
  return rig.clock() == config::RigConfig::REAL_TIME || rig.timing().lockstep_liveliness();
}

inline bool is_loop(TopicKind k) { return k == TopicKind::kLoop || k == TopicKind::kLoopRequest; }

inline const char* writer_profile(TopicKind k) {
  switch (k) {
    case TopicKind::kLoop: return "ehs_loop_writer";
    case TopicKind::kLoopRequest: return "ehs_request_writer";
    case TopicKind::kState: return "ehs_state_writer";
    case TopicKind::kCommand: return "ehs_command_writer";
  }
  return "";
}

inline const char* reader_profile(TopicKind k) {
  switch (k) {
    case TopicKind::kLoop: return "ehs_loop_reader";
    case TopicKind::kLoopRequest: return "ehs_request_reader";
    case TopicKind::kState: return "ehs_state_reader";
    case TopicKind::kCommand: return "ehs_command_reader";
  }
  return "";
}

}  // namespace ehs::services
