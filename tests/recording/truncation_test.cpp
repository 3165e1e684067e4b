// A file cut anywhere inside its last record (a writer killed mid-write)
// reads back every earlier record and warns where and how much was dropped.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <string>

#include "recording/record_format.h"
#include "recording/record_reader.h"
#include "recording/record_writer.h"
#include "recording/recording.h"
#include "recording/recording_error.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording {
namespace {
using google::protobuf::util::MessageDifferencer;

struct Written {
  std::string bytes;
  std::vector<Record> records;
  std::uint64_t header_end = 0;   // offset of the first data record
  std::uint64_t last_start = 0;   // offset of the last record
};

Written write_sample_file(const std::string& path) {
  Written w;
  w.records = testing::one_of_each_kind(2);
  // Last, a record above 127 bytes, so its length prefix takes two bytes.
  ModeAck ack;
  ack.set_request_id(77);
  ack.set_reason(std::string(300, 'r'));
  Record last;
  *last.mutable_mode_ack() = ack;
  w.records.push_back(last);
  RecordWriter writer(path, testing::full_header(4));
  w.header_end = writer.bytes_flushed();
  for (std::size_t i = 0; i + 1 < w.records.size(); ++i) writer.write(w.records[i]);
  writer.flush();
  w.last_start = writer.bytes_flushed();
  writer.write(w.records.back());
  writer.close();
  w.bytes = testing::read_bytes(path);
  return w;
}

TEST(RecordingTruncation, EveryCutInsideTheLastRecordKeepsTheEarlierOnes) {
  testing::ScratchDir dir;
  const std::string full = dir.file("full.ehsrec");
  const Written w = write_sample_file(full);
  ASSERT_GT(w.bytes.size(), w.last_start + 1);
  const std::size_t earlier = w.records.size() - 1;
  const std::string cut_path = dir.file("cut.ehsrec");

  for (std::uint64_t cut = w.last_start; cut < w.bytes.size(); ++cut) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    testing::write_bytes(cut_path, w.bytes.substr(0, cut));
    RecordReader reader(cut_path);
    Record r;
    std::size_t n = 0;
    while (reader.next(r)) {
      ASSERT_LT(n, earlier);
      EXPECT_TRUE(MessageDifferencer::Equals(r, w.records[n]));
      ++n;
    }
    EXPECT_EQ(n, earlier);
    if (cut == w.last_start) {  // a cut at a record boundary is a clean end
      EXPECT_FALSE(reader.truncated_tail().has_value());
      EXPECT_EQ(reader.warning(), "");
      continue;
    }
    ASSERT_TRUE(reader.truncated_tail().has_value());
    EXPECT_EQ(reader.truncated_tail()->offset, w.last_start);
    EXPECT_EQ(reader.truncated_tail()->discarded_bytes, cut - w.last_start);
    const std::string warning = reader.warning();
    EXPECT_NE(warning.find(cut_path + ": truncated tail: " + std::to_string(cut - w.last_start) +
                           " bytes from offset " + std::to_string(w.last_start) + " discarded"),
              std::string::npos)
        << warning;
    EXPECT_NE(warning.find("the " + std::to_string(earlier) + " records before it are intact"),
              std::string::npos)
        << warning;
    EXPECT_NE(warning.find("flushed every 1000 records or 0.1 s"), std::string::npos) << warning;
  }
}

TEST(RecordingTruncation, TheDetailSaysWhichPartIsMissing) {
  testing::ScratchDir dir;
  const Written w = write_sample_file(dir.file("full.ehsrec"));
  const std::string cut_path = dir.file("cut.ehsrec");
  auto detail_at = [&](std::uint64_t cut) {
    testing::write_bytes(cut_path, w.bytes.substr(0, cut));
    const Recording rec = read_recording(cut_path);
    EXPECT_TRUE(rec.truncated_tail.has_value());
    EXPECT_EQ(rec.warning.empty(), false);
    return rec.truncated_tail ? rec.truncated_tail->detail : std::string();
  };
  EXPECT_EQ(detail_at(w.last_start + 1), "length prefix incomplete after 1 byte");
  EXPECT_NE(detail_at(w.last_start + 3).find("payload incomplete: 1 of "), std::string::npos);
  EXPECT_EQ(detail_at(w.bytes.size() - 1), "checksum incomplete: 3 of 4 bytes");
}

TEST(RecordingTruncation, ACutBeforeTheHeaderIsCompleteIsAnError) {
  testing::ScratchDir dir;
  const Written w = write_sample_file(dir.file("full.ehsrec"));
  const std::string cut_path = dir.file("cut.ehsrec");
  for (std::uint64_t cut = 1; cut < w.header_end; ++cut) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    testing::write_bytes(cut_path, w.bytes.substr(0, cut));
    try {
      RecordReader reader(cut_path);
      FAIL() << "expected RecordingError";
    } catch (const RecordingError& e) {
      EXPECT_EQ(e.file(), cut_path);
      const std::string what = e.what();
      if (cut < format::kPreambleBytes) {
        EXPECT_NE(what.find("file ends inside the preamble"), std::string::npos) << what;
      } else if (cut == format::kPreambleBytes) {
        EXPECT_NE(what.find("no header record"), std::string::npos) << what;
      } else {
        EXPECT_EQ(e.offset(), format::kPreambleBytes);
        EXPECT_NE(what.find("the header record is incomplete"), std::string::npos) << what;
      }
    }
  }
}

}  // namespace
}  // namespace ehs::recording
