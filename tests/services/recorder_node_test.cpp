// ehs-recorder without DDS: the bytes it records are the wire bytes
// (PubSubType::serialize) of every topic type, and RecorderNode writes every
// sample, keeps the first error and ignores samples after close.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "recording/cdr_codec.h"
#include "recording/run_recording.h"
#include "services/pubsub/topic_types.h"
#include "services/recorder/recorder_node.h"
#include "tests/recording/cdr_fill.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::services::recorder {
namespace {

template <class M>
void same_bytes_as_the_wire() {
  std::vector<recording::FieldValue> expected;
  const std::string filled = recording::testing::cdr_with_every_field(
      *recording::schema_of(recording::TopicOf<M>::type), 5, &expected);
  M m;
  ASSERT_TRUE(recording::from_cdr(filled, m));
  typename TopicType<M>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  const std::string wire(reinterpret_cast<const char*>(payload.data), payload.length);
  EXPECT_EQ(recording::to_cdr(m), wire) << recording::TopicOf<M>::type;
  EXPECT_EQ(wire, filled) << recording::TopicOf<M>::type;
}

TEST(RecorderWireBytes, CodecEqualsPubSubTypeSerializeForEveryTopic) {
  same_bytes_as_the_wire<msg::SensorSample>();
  same_bytes_as_the_wire<msg::FilteredState>();
  same_bytes_as_the_wire<msg::ValveRequest>();
  same_bytes_as_the_wire<msg::ValveCommand>();
  same_bytes_as_the_wire<msg::GroundTruth>();
  same_bytes_as_the_wire<msg::SupervisorStatus>();
  same_bytes_as_the_wire<msg::ModeCommand>();
  same_bytes_as_the_wire<msg::ModeAck>();
  same_bytes_as_the_wire<msg::TimingStats>();
  same_bytes_as_the_wire<msg::ServiceState>();
}

TEST(RecorderNode, WritesEverySampleAndKeepsTheFirstError) {
  recording::testing::ScratchDir dir;
  const std::string path = dir.file("r.mcap");
  {
    recording::RunWriter w(path, {}, {}, {});
    RecorderNode node(w);
    const std::size_t sensor = recording::RunWriter::topic_index("ehs/sensor_sample");
    msg::SensorSample s;
    for (std::uint64_t k = 0; k < 5; ++k) {
      s.stamp().seq(k);
      node.on_sample(sensor, 1000 + k, k == 0 ? 0 : 500 + static_cast<std::int64_t>(k),
                     recording::to_cdr(s));
    }
    node.on_sample(99, 1, 1, "x");  // no such topic: counted, not thrown
    node.on_sample(98, 1, 1, "y");
    EXPECT_EQ(node.counts().messages, 5U);
    EXPECT_EQ(node.counts().failed, 2U);
    EXPECT_NE(node.first_error(), "");
    node.flush();
    EXPECT_EQ(node.counts().flushed, 5U);
    node.close();
    node.on_sample(sensor, 9, 9, recording::to_cdr(s));  // after close: ignored
    EXPECT_EQ(node.counts().messages, 5U);
  }
  const recording::Recording r = recording::read_recording(path);
  const auto got = r.all<msg::SensorSample>();
  ASSERT_EQ(got.size(), 5U);
  EXPECT_EQ(got[3].msg.stamp().seq(), 3U);
  EXPECT_EQ(got[3].log_time_ns, 1003U);
  EXPECT_EQ(r.file.messages[got[0].index].publish_time_ns, 1000U);  // 0: the log time
  EXPECT_EQ(r.file.messages[got[2].index].publish_time_ns, 502U);
}

}  // namespace
}  // namespace ehs::services::recorder
