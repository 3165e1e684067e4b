#pragma once
// The rig topics a recording has one MCAP channel each for: topic name
// (services/topics/topic_names.h) and IDL type, in channel order, and the
// topic of each generated type (TopicOf<msg::T>).

#include <array>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <string_view>

#include "idl/ehs_topics.h"
#include "services/topics/topic_names.h"

namespace ehs::recording {

struct RigTopic {
  std::string_view topic;  // "ehs/sensor_sample"
  std::string_view type;   // "SensorSample" (idl/ehs_topics.idl)
};

template <class M>
struct TopicOf;

#define EHS_RECORDED_TOPIC(T, NAME)                                \
  template <>                                                       \
  struct TopicOf<msg::T> {                                          \
    static constexpr std::string_view topic = services::topics::NAME; \
    static constexpr std::string_view type = #T;                    \
  }

EHS_RECORDED_TOPIC(SensorSample, kSensorSample);
EHS_RECORDED_TOPIC(FilteredState, kFilteredState);
EHS_RECORDED_TOPIC(ValveRequest, kValveRequest);
EHS_RECORDED_TOPIC(ValveCommand, kValveCommand);
EHS_RECORDED_TOPIC(GroundTruth, kGroundTruth);
EHS_RECORDED_TOPIC(SupervisorStatus, kSupervisorStatus);
EHS_RECORDED_TOPIC(ModeCommand, kModeCommand);
EHS_RECORDED_TOPIC(ModeAck, kModeAck);
EHS_RECORDED_TOPIC(TimingStats, kTimingStats);
EHS_RECORDED_TOPIC(ServiceState, kServiceState);

#undef EHS_RECORDED_TOPIC

template <class M>
constexpr RigTopic rig_topic() {
  return {TopicOf<M>::topic, TopicOf<M>::type};
}

inline constexpr std::array<RigTopic, 10> kRigTopics = {
    rig_topic<msg::SensorSample>(),     rig_topic<msg::FilteredState>(),
    rig_topic<msg::ValveRequest>(),     rig_topic<msg::ValveCommand>(),
    rig_topic<msg::GroundTruth>(),      rig_topic<msg::SupervisorStatus>(),
    rig_topic<msg::ModeCommand>(),      rig_topic<msg::ModeAck>(),
    rig_topic<msg::TimingStats>(),      rig_topic<msg::ServiceState>(),
};

template <class M, class = void>
struct HasStamp : std::false_type {};
template <class M>
struct HasStamp<M, std::void_t<decltype(std::declval<const M&>().stamp())>> : std::true_type {};

// The publish time a message carries itself (its stamp's, or its own field).
template <class M>
std::int64_t own_publish_time_ns(const M& m) {
  if constexpr (HasStamp<M>::value) {
    return m.stamp().publish_time_ns();
  } else {
    return m.publish_time_ns();
  }
}

}  // namespace ehs::recording
