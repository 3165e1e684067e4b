// The flush policy bounds what a killed writer loses; the writer refuses what
// it must not write.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <limits>
#include <stdexcept>
#include <string>

#include "recording/record_reader.h"
#include "recording/record_writer.h"
#include "recording/recording.h"
#include "recording/recording_error.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording {
namespace {

constexpr double kNever = 1e9;  // a sample-time limit no test run reaches

// Records another reader sees in the file right now (what survives a kill -9).
std::size_t records_on_disk(const std::string& path) {
  const Recording rec = read_recording(path);
  EXPECT_FALSE(rec.truncated_tail.has_value()) << rec.warning;
  return rec.records.size();
}

TEST(FlushPolicy, EveryNRecordsReachTheFile) {
  testing::ScratchDir dir;
  const std::string path = dir.file("n.ehsrec");
  FlushPolicy policy;
  policy.max_records = 10;
  policy.max_sample_time_s = kNever;
  RecordWriter writer(path, Header{}, policy);
  EXPECT_EQ(records_on_disk(path), 0U);  // the header is on disk from the start
  const auto records = testing::sensor_records(45, 0.001);
  for (std::size_t i = 0; i < records.size(); ++i) {
    writer.write(records[i]);
    const std::size_t written = i + 1;
    EXPECT_EQ(records_on_disk(path), written - written % 10) << "after " << written;
    EXPECT_EQ(writer.records_flushed(), written - written % 10);
    EXPECT_EQ(writer.bytes_flushed(), testing::read_bytes(path).size());
  }
  writer.flush();
  EXPECT_EQ(records_on_disk(path), records.size());
}

TEST(FlushPolicy, EveryXSecondsOfSampleTimeReachTheFile) {
  testing::ScratchDir dir;
  const std::string path = dir.file("t.ehsrec");
  const double dt = 1.0 / 1024.0;  // exact in binary, so the bound is exact
  FlushPolicy policy;
  policy.max_records = 1'000'000;
  policy.max_sample_time_s = 8 * dt;
  RecordWriter writer(path, Header{}, policy);
  const auto records = testing::sensor_records(100, dt);
  for (std::size_t i = 0; i < records.size(); ++i) {
    writer.write(records[i]);
    const double newest = records[i].sensor().t();
    // Nothing older than max_sample_time_s before the newest record is held back...
    std::size_t must = 0;
    for (std::size_t j = 0; j <= i; ++j) {
      if (records[j].sensor().t() <= newest - policy.max_sample_time_s) must = j + 1;
    }
    const std::size_t on_disk = records_on_disk(path);
    EXPECT_GE(on_disk, must) << "after record " << i;
    // ...and the buffer is flushed exactly when it spans 8 samples (every 9th record).
    EXPECT_EQ(on_disk, (i + 1) - (i + 1) % 9) << "after record " << i;
  }
}

TEST(FlushPolicy, RecordsWithoutSampleTimeOnlyCountTowardsN) {
  testing::ScratchDir dir;
  const std::string path = dir.file("nt.ehsrec");
  FlushPolicy policy;
  policy.max_records = 3;
  policy.max_sample_time_s = 1e-9;
  RecordWriter writer(path, Header{}, policy);
  Record no_t;
  no_t.mutable_mode_command()->set_request_id(1);
  writer.write(no_t);
  writer.write(no_t);
  EXPECT_EQ(records_on_disk(path), 0U);
  writer.write(no_t);
  EXPECT_EQ(records_on_disk(path), 3U);
}

TEST(FlushPolicy, AWriterKilledWithSigkillLosesLessThanNRecords) {
  testing::ScratchDir dir;
  const std::string path = dir.file("killed.ehsrec");
  constexpr std::uint32_t kN = 7;
  constexpr std::size_t kWritten = 100;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    FlushPolicy policy;
    policy.max_records = kN;
    policy.max_sample_time_s = kNever;
    RecordWriter writer(path, Header{}, policy);
    for (const Record& r : testing::sensor_records(kWritten, 0.001)) writer.write(r);
    ::raise(SIGKILL);  // no destructor, no flush: like kill -9
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);

  const Recording rec = read_recording(path);
  EXPECT_EQ(rec.records.size(), kWritten - kWritten % kN);  // 98: the last 2 were buffered
  EXPECT_GT(rec.records.size(), kWritten - kN);
  EXPECT_EQ(rec.header.flush_max_records(), kN);
  for (std::size_t i = 0; i < rec.records.size(); ++i) {
    EXPECT_EQ(rec.records[i].sensor().seq(), i);
  }
}

TEST(FlushPolicy, InvalidPoliciesAreRejectedWithTheValue) {
  FlushPolicy zero;
  zero.max_records = 0;
  EXPECT_THROW(zero.validate(), std::invalid_argument);
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    FlushPolicy p;
    p.max_sample_time_s = bad;
    try {
      p.validate();
      FAIL() << "accepted max_sample_time_s " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("max_sample_time_s must be a positive"),
                std::string::npos);
    }
  }
  testing::ScratchDir dir;
  EXPECT_THROW(RecordWriter(dir.file("x.ehsrec"), Header{}, zero), std::invalid_argument);
  EXPECT_NO_THROW(FlushPolicy{}.validate());
}

TEST(RecordWriter, AFileThatCannotBeCreatedIsAnError) {
  testing::ScratchDir dir;
  const std::string path = dir.file("no/such/dir/x.ehsrec");
  try {
    RecordWriter writer(path, Header{});
    FAIL() << "expected RecordingError";
  } catch (const RecordingError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.problem(), "cannot create the file: No such file or directory");
  }
}

TEST(RecordWriter, RefusesHeadersEmptyRecordsAndWritesAfterClose) {
  testing::ScratchDir dir;
  RecordWriter writer(dir.file("x.ehsrec"), Header{});
  Record header;
  header.mutable_header();
  EXPECT_THROW(writer.write(header), std::invalid_argument);
  EXPECT_THROW(writer.write(Record{}), std::invalid_argument);
  writer.close();
  EXPECT_THROW(writer.write(testing::sensor_records(1, 0.001)[0]), std::logic_error);
  EXPECT_EQ(writer.records_written(), 0U);
}

TEST(RecordWriter, ARecordAboveTheSizeLimitIsRefusedAndTheFileStaysValid) {
  testing::ScratchDir dir;
  const std::string path = dir.file("big.ehsrec");
  RecordWriter writer(path, Header{});
  writer.write(testing::sensor_records(1, 0.001)[0]);
  Record big;
  big.mutable_service_state()->set_detail(std::string(2U << 20U, 'x'));
  try {
    writer.write(big);
    FAIL() << "expected RecordingError";
  } catch (const RecordingError& e) {
    EXPECT_NE(e.problem().find("a 'service_state' record of 2097"), std::string::npos)
        << e.what();
    EXPECT_NE(e.problem().find("exceeds the limit of 1048576 bytes"), std::string::npos);
  }
  writer.write(testing::sensor_records(2, 0.001)[1]);
  writer.close();
  EXPECT_EQ(read_recording(path).records.size(), 2U);
}

}  // namespace
}  // namespace ehs::recording
