// The instance handle of a keyed topic (TimingStats: service, topic) does not
// depend on the key hashed before it. It did with the generated type alone,
// and ehs-rig lost final timing reports to it (services/pubsub/topic_types.h).
#include <vector>

#include <gtest/gtest.h>

#include "services/pubsub/topic_types.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;

msg::TimingStats stats(const char* service, const char* topic) {
  msg::TimingStats s;
  s.service(service);
  s.topic(topic);
  return s;
}

// What a reader of every service's statistics hashes, in the order they come.
std::vector<msg::TimingStats> every_service() {
  return {stats(topics::kServiceSupervisor, topics::kValveRequest),
          stats(topics::kServiceSupervisor, topics::kSensorSample),
          stats(topics::kServiceController, topics::kFilteredState),
          stats(topics::kServiceFilter, topics::kSensorSample)};
}

template <class Type>
InstanceHandle_t handle(Type& type, msg::TimingStats s) {
  InstanceHandle_t h;
  EXPECT_TRUE(type.getKey(&s, &h));
  return h;
}

TEST(TopicKey, TheSameKeyHasTheSameHandleWhateverWasHashedBefore) {
  const msg::TimingStats plant = stats(topics::kServicePlant, topics::kValveCommand);
  TopicType<msg::TimingStats>::PubSub first;
  const InstanceHandle_t alone = handle(first, plant);
  TopicType<msg::TimingStats>::PubSub type;
  for (const msg::TimingStats& other : every_service()) {
    handle(type, other);
    EXPECT_TRUE(handle(type, plant) == alone) << "after " << other.service() << " " << other.topic();
  }
}

// The cause, kept as a test: the generated type alone gives the plant's key
// another handle after the supervisor's. If this fails, fastddsgen clears its
// key buffer itself and ClearedKeyPubSubType can go.
TEST(TopicKey, TheGeneratedTypeAloneHashesWhatTheKeyBeforeLeftInItsPadding) {
  const msg::TimingStats plant = stats(topics::kServicePlant, topics::kValveCommand);
  msg::TimingStatsPubSubType raw;
  const InstanceHandle_t alone = handle(raw, plant);
  handle(raw, stats(topics::kServiceSupervisor, topics::kValveRequest));
  EXPECT_FALSE(handle(raw, plant) == alone);
}

}  // namespace
}  // namespace ehs::services
