#pragma once
// Which generated PubSubType serialises which topic type (DDS side only).

#include <algorithm>
#include <cstring>
#include <mutex>

#include "idl/ehs_topicsPubSubTypes.h"

namespace ehs::services {

// A generated PubSubType whose getKey starts from a cleared key buffer, one
// call at a time. fastddsgen 2.3.0's getKey serialises the key into a buffer
// it reuses and never clears, and Fast CDR skips alignment padding without
// writing it: the padding after the first key string (TimingStats: service,
// then topic) kept what the previous key left there, so one (service, topic)
// hashed to a different instance handle after each different key. A reader
// computes the handle itself (Fast DDS 2.9 sends the key hash only to readers
// that expect inline QoS), so ehs-rig's TimingStats reader counted instances
// per (key, key before it), reached max_instances (10), and Fast DDS marked
// the next sample that looked new as irrelevant: acknowledged to the writer,
// never delivered. That was the lost final timing report (the plant's: its
// 9-character name leaves two padding bytes). The buffer and the MD5 state
// are shared by every endpoint of the topic in the participant, so calls are
// serialised too.
template <class Generated>
class ClearedKeyPubSubType : public Generated {
 public:
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (this->m_keyBuffer != nullptr) std::memset(this->m_keyBuffer, 0, key_buffer_size());
    return Generated::getKey(data, handle, force_md5);
  }

 private:
  // As the generated constructor allocates it: the key's size, at least a key hash.
  static std::size_t key_buffer_size() {
    constexpr std::size_t kKeyHashSize = 16;
    return std::max<std::size_t>(Generated::type::getKeyMaxCdrSerializedSize(), kKeyHashSize);
  }

  std::mutex mu_;
};

template <class T>
struct TopicType;

#define EHS_TOPIC_TYPE(T) \
  template <>             \
  struct TopicType<msg::T> { using PubSub = ClearedKeyPubSubType<msg::T##PubSubType>; }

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
