// Recordings (recording/run_writer.h, run_recording.h): every topic type
// through the writer and back, field for field, by the generated types and by
// the schema-driven decoder; the summary against the data; the run metadata
// and attachments; a recording from another IDL refused.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "recording/mcap/mcap_reader.h"
#include "recording/ros2msg_decoder.h"
#include "recording/run_recording.h"
#include "recording/run_writer.h"
#include "recording/topic_schemas.h"
#include "tests/recording/cdr_fill.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording {
namespace {

using testing::cdr_with_every_field;
using testing::ScratchDir;

template <class M>
void round_trip_through_the_generated_type(const TopicSchema& schema) {
  std::vector<FieldValue> expected;
  const std::string bytes = cdr_with_every_field(schema, 3, &expected);
  M m;
  ASSERT_TRUE(from_cdr(bytes, m)) << schema.type;
  EXPECT_EQ(to_cdr(m), bytes) << schema.type << ": the generated type changes the bytes";
  const auto fields = Ros2MsgDecoder(schema.text).decode(to_cdr(m));
  ASSERT_EQ(fields.size(), expected.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    EXPECT_EQ(fields[i].value, expected[i]) << schema.type << "." << fields[i].name;
  }
}

TEST(RunRecording, EveryTopicTypeHasASchemaAndRoundTripsFieldForField) {
  ASSERT_EQ(kRigTopics.size(), 10U);
  for (const RigTopic& t : kRigTopics) ASSERT_NE(schema_of(t.type), nullptr) << t.type;
  round_trip_through_the_generated_type<msg::SensorSample>(*schema_of("SensorSample"));
  round_trip_through_the_generated_type<msg::FilteredState>(*schema_of("FilteredState"));
  round_trip_through_the_generated_type<msg::ValveRequest>(*schema_of("ValveRequest"));
  round_trip_through_the_generated_type<msg::ValveCommand>(*schema_of("ValveCommand"));
  round_trip_through_the_generated_type<msg::GroundTruth>(*schema_of("GroundTruth"));
  round_trip_through_the_generated_type<msg::SupervisorStatus>(*schema_of("SupervisorStatus"));
  round_trip_through_the_generated_type<msg::ModeCommand>(*schema_of("ModeCommand"));
  round_trip_through_the_generated_type<msg::ModeAck>(*schema_of("ModeAck"));
  round_trip_through_the_generated_type<msg::TimingStats>(*schema_of("TimingStats"));
  round_trip_through_the_generated_type<msg::ServiceState>(*schema_of("ServiceState"));
}

TEST(RunRecording, SchemasMirrorTheIdl) {
  // Nested struct after the separator, arrays fixed, enums and strings as CDR writes them.
  const std::string request = schema_of("ValveRequest")->text;
  EXPECT_EQ(request.rfind("SampleStamp stamp\nuint32 law\nfloat64 u_ma\n", 0), 0U) << request;
  EXPECT_NE(request.find("float64[9] theta\n" + std::string(80, '=') + "\nMSG: ehs_msgs/SampleStamp\n"),
            std::string::npos);
  EXPECT_STREQ(schema_of("ValveRequest")->name, "ehs_msgs/msg/ValveRequest");
  const std::string status = schema_of("SupervisorStatus")->text;
  EXPECT_NE(status.find("uint32 mode\nuint32 active_law\nbool safe_state\n"), std::string::npos);
  EXPECT_NE(status.find("string fault_reason\n"), std::string::npos);
}

// Every channel, metadata, attachments; the summary agrees with the data.
TEST(RunRecording, WriterAndReaderAgreeAndTheSummaryMatchesTheData) {
  ScratchDir dir;
  const std::string path = dir.file("run.mcap");
  RunInfo info;
  info.software_version = "test 1";
  info.source = kSourceRig;
  info.clock = kClockLockstep;
  info.controller = "narc";
  info.gains_preset = "stable";
  info.label = "a label";
  info.scenario = "s";
  info.start_time_unix_ns = 1700000000000000000;
  ParameterSet params{{1, 2, 3, 4, 5, 6, 7, 8, 9}, {0.5}, {}, {}};
  mcap::WriterOptions o;
  o.flush.max_records = 7;
  {
    RunWriter w(path, info, params, {{kScenarioAttachment, "name: \"s\"\n"}}, o);
    for (std::uint64_t k = 0; k < 100; ++k) {
      msg::SensorSample s;
      s.stamp().seq(k);
      s.stamp().sample_time_s(0.001 * static_cast<double>(k));
      s.x1(static_cast<double>(k));
      w.write(s, 1000 + k * 1000000);
      if (k % 10 == 0) {
        msg::ServiceState st;
        st.service("ehs-plant");
        st.detail("k=" + std::to_string(k));
        st.publish_time_ns(77);
        w.write(st, 1000 + k * 1000000);
      }
    }
    w.close();
  }
  const Recording r = read_recording(path);
  EXPECT_EQ(r.warning, "");
  EXPECT_EQ(r.file.channels.size(), kRigTopics.size());
  EXPECT_EQ(r.info.label, "a label");
  EXPECT_EQ(r.info.clock, kClockLockstep);
  EXPECT_EQ(r.info.start_time_unix_ns, 1700000000000000000);
  EXPECT_EQ(r.info.flush_max_records, 7U);
  EXPECT_EQ(r.parameters.nominal, params.nominal);
  EXPECT_EQ(r.parameters.min, params.min);
  ASSERT_TRUE(r.scenario);
  EXPECT_EQ(r.scenario->name(), "s");

  const auto sensors = r.all<msg::SensorSample>();
  const auto states = r.all<msg::ServiceState>();
  ASSERT_EQ(sensors.size(), 100U);
  ASSERT_EQ(states.size(), 10U);
  EXPECT_EQ(sensors[42].msg.stamp().seq(), 42U);
  EXPECT_EQ(sensors[42].msg.x1(), 42.0);
  EXPECT_EQ(states[3].msg.detail().to_string(), "k=30");
  // Publish time: the message's own, else the log time.
  const mcap::Message& first_state = r.file.messages[states[0].index];
  EXPECT_EQ(first_state.publish_time_ns, 77U);
  EXPECT_EQ(r.file.messages[sensors[5].index].publish_time_ns, 1000 + 5 * 1000000U);

  ASSERT_TRUE(r.file.summary);
  const mcap::Statistics& s = *r.file.summary;
  EXPECT_EQ(s.message_count, 110U);
  const auto sensor_channel = r.file.channel_by_topic("ehs/sensor_sample")->id;
  const auto state_channel = r.file.channel_by_topic("ehs/service_state")->id;
  EXPECT_EQ(s.channel_message_counts.at(sensor_channel), 100U);
  EXPECT_EQ(s.channel_message_counts.at(state_channel), 10U);
  EXPECT_EQ(s.message_start_time_ns, 1000U);
  EXPECT_EQ(s.message_end_time_ns, 1000 + 99 * 1000000U);
  EXPECT_EQ(s.channel_count, kRigTopics.size());
  EXPECT_EQ(s.metadata_count, 2U);
  EXPECT_EQ(s.attachment_count, 1U);
}

TEST(RunRecording, AChannelOfAnotherIdlIsRefused) {
  ScratchDir dir;
  const std::string path = dir.file("other.mcap");
  {
    mcap::McapWriter w(path, {});
    const auto schema = w.add_schema("ehs_msgs/msg/SensorSample", "ros2msg", "float64 x1\n");
    const auto c = w.add_channel(schema, "ehs/sensor_sample", "cdr");
    w.write(c, 0, 0, std::string("\x00\x01\x00\x00", 4) + std::string(8, '\0'));
    w.close();
  }
  const Recording r = read_recording(path);
  try {
    (void)r.all<msg::SensorSample>();
    ADD_FAILURE() << "a SensorSample of another schema was decoded";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("recorded with another idl/ehs_topics.idl"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(r.all<msg::ValveRequest>().empty());  // no such channel: no messages
}

TEST(RunRecording, ATruncatedMessageIsAnError) {
  ScratchDir dir;
  const std::string path = dir.file("short.mcap");
  {
    RunWriter w(path, {}, {}, {});
    msg::SensorSample s;
    w.write_serialized(RunWriter::topic_index("ehs/sensor_sample"), 1, 1, to_cdr(s).substr(0, 20));
    w.close();
  }
  const Recording r = read_recording(path);
  EXPECT_THROW((void)r.all<msg::SensorSample>(), RecordingError);
  EXPECT_THROW(Ros2MsgDecoder(schema_of("SensorSample")->text).decode(to_cdr(msg::SensorSample{}).substr(0, 20)),
               std::runtime_error);
}

}  // namespace
}  // namespace ehs::recording
