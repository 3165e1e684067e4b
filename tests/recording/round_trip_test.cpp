// Every record kind survives a write and a read unchanged; conversions from
// the in-process signal types are field for field.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "recording/record_convert.h"
#include "recording/record_reader.h"
#include "recording/record_writer.h"
#include "recording/recording.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording {
namespace {
using google::protobuf::util::MessageDifferencer;

TEST(RecordingRoundTrip, GeneratedRecordsHaveEveryFieldSet) {
  // Guards the round trip below against comparing empty messages.
  for (const Record& r : testing::one_of_each_kind(5)) {
    const auto* kind = r.GetDescriptor()->FindFieldByNumber(static_cast<int>(r.kind_case()));
    const auto& sub = r.GetReflection()->GetMessage(r, kind);
    const auto* d = sub.GetDescriptor();
    for (int i = 0; i < d->field_count(); ++i) {
      const auto* f = d->field(i);
      if (f->is_repeated()) {
        EXPECT_EQ(sub.GetReflection()->FieldSize(sub, f), 9) << kind->name() << "." << f->name();
      } else {
        EXPECT_TRUE(sub.GetReflection()->HasField(sub, f)) << kind->name() << "." << f->name();
      }
    }
  }
}

TEST(RecordingRoundTrip, EveryRecordKindAndTheHeaderReadBackEqual) {
  testing::ScratchDir dir;
  const std::string path = dir.file("all.ehsrec");
  const Header header = testing::full_header(7);
  // Twice each, with different values, so order and independence are checked too.
  std::vector<Record> written = testing::one_of_each_kind(11);
  for (Record& r : testing::one_of_each_kind(23)) written.push_back(std::move(r));
  {
    RecordWriter writer(path, header, FlushPolicy{});
    for (const Record& r : written) writer.write(r);
    writer.close();
    EXPECT_EQ(writer.records_written(), written.size());
  }

  RecordReader reader(path);
  EXPECT_EQ(reader.format_version(), 1);
  Header expected = header;
  expected.set_flush_max_records(FlushPolicy::kDefaultMaxRecords);
  expected.set_flush_max_sample_time_s(FlushPolicy::kDefaultMaxSampleTimeS);
  EXPECT_TRUE(MessageDifferencer::Equals(reader.header(), expected))
      << reader.header().DebugString();
  EXPECT_TRUE(reader.header().scenario().has_controller());

  Record r;
  std::size_t i = 0;
  while (reader.next(r)) {
    ASSERT_LT(i, written.size());
    EXPECT_TRUE(MessageDifferencer::Equals(r, written[i])) << "record " << i << ":\n"
                                                           << r.DebugString();
    ++i;
  }
  EXPECT_EQ(i, written.size());
  EXPECT_EQ(reader.records_read(), written.size());
  EXPECT_FALSE(reader.truncated_tail().has_value());
  EXPECT_EQ(reader.warning(), "");
  EXPECT_FALSE(reader.next(r));  // stays at the end
}

TEST(RecordingRoundTrip, ReadRecordingHoldsTheSameAsTheStream) {
  testing::ScratchDir dir;
  const std::string path = dir.file("whole.ehsrec");
  const auto written = testing::one_of_each_kind(3);
  {
    RecordWriter writer(path, testing::full_header(1));
    for (const Record& r : written) writer.write(r);
  }  // the destructor flushes and closes
  const Recording rec = read_recording(path);
  EXPECT_EQ(rec.path, path);
  EXPECT_EQ(rec.format_version, 1);
  EXPECT_EQ(rec.header.label(), testing::full_header(1).label());
  ASSERT_EQ(rec.records.size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_TRUE(MessageDifferencer::Equals(rec.records[i], written[i])) << i;
  }
  EXPECT_FALSE(rec.truncated_tail.has_value());
  EXPECT_EQ(rec.warning, "");
}

TEST(RecordingRoundTrip, HeaderOnlyFileIsAValidEmptyRecording) {
  testing::ScratchDir dir;
  const std::string path = dir.file("empty.ehsrec");
  Header h;
  h.set_source(EHS_RIG);
  h.set_clock(REAL_TIME);
  h.set_start_time_unix_ns(1'700'000'000'123'456'789);
  { RecordWriter writer(path, h); }
  RecordReader reader(path);
  EXPECT_EQ(reader.header().source(), EHS_RIG);
  EXPECT_EQ(reader.header().clock(), REAL_TIME);
  EXPECT_EQ(reader.header().start_time_unix_ns(), 1'700'000'000'123'456'789);
  Record r;
  EXPECT_FALSE(reader.next(r));
  EXPECT_FALSE(reader.truncated_tail().has_value());
}

TEST(RecordConvert, SensorAndFilteredAreFieldForField) {
  plant::SensorSample s{42, 0.042, 0.0123, -0.045, 2.41e6, 3.53e6};
  const SensorSample r = to_record(s, 111, 222);
  EXPECT_EQ(r.seq(), 42U);
  EXPECT_EQ(r.t(), 0.042);
  EXPECT_EQ(r.origin_time_ns(), 111);
  EXPECT_EQ(r.publish_time_ns(), 222);
  const plant::SensorSample back = from_record(r);
  EXPECT_EQ(back.seq, s.seq);
  EXPECT_EQ(back.t, s.t);
  EXPECT_EQ(back.x1, s.x1);
  EXPECT_EQ(back.x2, s.x2);
  EXPECT_EQ(back.p1, s.p1);
  EXPECT_EQ(back.p2, s.p2);

  control::FilteredState f{7, 0.007, 0.001, 0.002, 2.0e6, 3.0e6};
  const FilteredState fr = to_record(f, 5, 6);
  EXPECT_EQ(fr.origin_time_ns(), 5);
  EXPECT_EQ(fr.publish_time_ns(), 6);
  const control::FilteredState fb = from_record(fr);
  EXPECT_EQ(fb.seq, f.seq);
  EXPECT_EQ(fb.t, f.t);
  EXPECT_EQ(fb.x1, f.x1);
  EXPECT_EQ(fb.x2, f.x2);
  EXPECT_EQ(fb.p1, f.p1);
  EXPECT_EQ(fb.p2, f.p2);
}

TEST(RecordConvert, ValveRequestCarriesOutputTelemetryAndReference) {
  control::ReferenceSample ref{0.05, 0.031, -0.002, -0.0012};
  control::ControlOutput out;
  out.u_ma = 3.5;
  out.u_unsaturated_ma = 12.5;
  out.telemetry.z1 = 1e-6;
  out.telemetry.z2 = 2e-5;
  out.telemetry.z3 = -0.3;
  out.telemetry.dhat = -250.0;
  out.telemetry.k3 = 2.3e-3;
  out.telemetry.xb3dot_hat = 4.5;
  for (std::size_t i = 0; i < out.telemetry.theta.size(); ++i) {
    out.telemetry.theta[i] = 1.0 + static_cast<double>(i);
  }
  const ValveRequest r = to_record(9, 0.009, 1, 2, "narc", ref, out);
  EXPECT_EQ(r.law(), "narc");
  EXPECT_EQ(r.seq(), 9U);
  EXPECT_EQ(r.t(), 0.009);
  ASSERT_EQ(r.theta_size(), 9);

  const control::ControlOutput back = control_output_of(r);
  EXPECT_EQ(back.u_ma, out.u_ma);
  EXPECT_EQ(back.u_unsaturated_ma, out.u_unsaturated_ma);
  EXPECT_EQ(back.telemetry.z1, out.telemetry.z1);
  EXPECT_EQ(back.telemetry.z2, out.telemetry.z2);
  EXPECT_EQ(back.telemetry.z3, out.telemetry.z3);
  EXPECT_EQ(back.telemetry.dhat, out.telemetry.dhat);
  EXPECT_EQ(back.telemetry.k3, out.telemetry.k3);
  EXPECT_EQ(back.telemetry.xb3dot_hat, out.telemetry.xb3dot_hat);
  EXPECT_EQ(back.telemetry.theta, out.telemetry.theta);
  const control::ReferenceSample rb = reference_of(r);
  EXPECT_EQ(rb.xd, ref.xd);
  EXPECT_EQ(rb.xd1, ref.xd1);
  EXPECT_EQ(rb.xd2, ref.xd2);
  EXPECT_EQ(rb.xd3, ref.xd3);
}

TEST(RecordConvert, ThetaOfTheWrongLengthIsRejected) {
  ValveRequest r;
  r.set_seq(17);
  r.add_theta(1.0);
  r.add_theta(2.0);
  try {
    (void)control_output_of(r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seq 17: theta has 2 entries, expected 9"),
              std::string::npos)
        << e.what();
  }
  r.clear_theta();  // a law without estimates (PID): zeros
  EXPECT_EQ(control_output_of(r).telemetry.theta, (std::array<double, 9>{}));
}

TEST(RecordConvert, MakeRecordWrapsEachKind) {
  EXPECT_EQ(make_record(SensorSample{}).kind_case(), Record::kSensor);
  EXPECT_EQ(make_record(FilteredState{}).kind_case(), Record::kFiltered);
  EXPECT_EQ(make_record(ValveRequest{}).kind_case(), Record::kRequest);
  EXPECT_EQ(make_record(ValveCommand{}).kind_case(), Record::kCommand);
  EXPECT_EQ(make_record(ModeCommand{}).kind_case(), Record::kModeCommand);
  EXPECT_EQ(make_record(ModeAck{}).kind_case(), Record::kModeAck);
  EXPECT_EQ(make_record(SupervisorStatus{}).kind_case(), Record::kStatus);
  EXPECT_EQ(make_record(TimingStats{}).kind_case(), Record::kTiming);
  EXPECT_EQ(make_record(ServiceState{}).kind_case(), Record::kServiceState);
  EXPECT_EQ(make_record(GroundTruth{}).kind_case(), Record::kTruth);
}

}  // namespace
}  // namespace ehs::recording
