#pragma once
// Which generated PubSubType serialises which topic type (DDS side only).

#include "idl/ehs_topicsPubSubTypes.h"

namespace ehs::services {

template <class T>
struct TopicType;

#define EHS_TOPIC_TYPE(T) \
  template <>             \
  struct TopicType<msg::T> { using PubSub = msg::T##PubSubType; }

EHS_TOPIC_TYPE(SensorSample);
EHS_TOPIC_TYPE(FilteredState);
EHS_TOPIC_TYPE(ValveRequest);
EHS_TOPIC_TYPE(ValveCommand);
EHS_TOPIC_TYPE(GroundTruth);
EHS_TOPIC_TYPE(SupervisorStatus);
EHS_TOPIC_TYPE(ModeCommand);
EHS_TOPIC_TYPE(ModeAck);
EHS_TOPIC_TYPE(TimingStats);
EHS_TOPIC_TYPE(ServiceState);

#undef EHS_TOPIC_TYPE

}  // namespace ehs::services
