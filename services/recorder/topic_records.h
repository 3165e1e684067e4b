#pragma once
// The recorder's conversion unit: one DDS topic sample (idl/ehs_topics.idl)
// to its recording record (idl/ehs_recording.proto) and back, field for field.
// No DDS participant here (the generated types need fastcdr only), so it is
// tested on its own (tests/services/recorder_convert_test.cpp).
//
// Plant time t: loop samples carry it in their stamp, the supervisor status
// as last_sample_time_s; mode commands, acks, timing stats and service states
// carry none, so the caller passes the newest plant time it has seen.
// The DDS command carries no mode either: the caller passes the newest mode
// from the supervisor status.

#include "idl/ehs_recording.pb.h"
#include "idl/ehs_topics.h"

namespace ehs::services::recorder {

recording::SensorSample to_record(const msg::SensorSample& m);
recording::FilteredState to_record(const msg::FilteredState& m);
// Throws std::invalid_argument for a law id outside ControlLawId.
recording::ValveRequest to_record(const msg::ValveRequest& m);
recording::ValveCommand to_record(const msg::ValveCommand& m, msg::SupervisorMode mode);
recording::SupervisorStatus to_record(const msg::SupervisorStatus& m);
recording::ModeCommand to_record(const msg::ModeCommand& m, double t);
recording::ModeAck to_record(const msg::ModeAck& m, double t);
recording::TimingStats to_record(const msg::TimingStats& m, double t);
recording::ServiceState to_record(const msg::ServiceState& m, double t);

// The way back (tests, replays). Fields the record does not hold come back 0:
// the request's xd2/xd3 are not on the DDS topic, TimingStats.rejected is not
// in the record.
msg::SensorSample to_msg(const recording::SensorSample& r);
msg::FilteredState to_msg(const recording::FilteredState& r);
// Throws std::invalid_argument for an unknown law name or a theta not of 9 entries.
msg::ValveRequest to_msg(const recording::ValveRequest& r);
msg::ValveCommand to_msg(const recording::ValveCommand& r);
msg::SupervisorStatus to_msg(const recording::SupervisorStatus& r);
msg::ModeCommand to_msg(const recording::ModeCommand& r);
msg::ModeAck to_msg(const recording::ModeAck& r);
msg::TimingStats to_msg(const recording::TimingStats& r);
msg::ServiceState to_msg(const recording::ServiceState& r);

}  // namespace ehs::services::recorder
