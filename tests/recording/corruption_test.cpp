// Damaged or foreign files give a RecordingError naming the file, the offset of
// the record at fault and what is wrong; nothing is silently skipped.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <functional>
#include <string>

#include "recording/record_format.h"
#include "recording/record_reader.h"
#include "recording/record_writer.h"
#include "recording/recording.h"
#include "recording/recording_error.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording {
namespace {

// Reads the whole file; returns the error, or fails the test if there is none.
RecordingError read_error(const std::string& path) {
  try {
    (void)read_recording(path);
  } catch (const RecordingError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a RecordingError reading " << path;
  return RecordingError(path, 0, "none");
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

std::string preamble() {
  std::string out;
  format::append_preamble(out);
  return out;
}

std::string frame(const Record& r) {
  std::string out;
  format::append_frame(r.SerializeAsString(), out);
  return out;
}

Record header_record() {
  Record r;
  r.mutable_header()->set_label("crafted");
  return r;
}

TEST(RecordingCorruption, AnyDamagedByteOfAMiddleRecordIsAnErrorAtItsOffset) {
  testing::ScratchDir dir;
  const std::string path = dir.file("good.ehsrec");
  // Enough records after the damaged one that a damaged length prefix reaching
  // past them is impossible (a single byte can make it at most 16383).
  const auto records = testing::sensor_records(1000, 0.001);
  std::uint64_t start = 0;
  std::uint64_t end = 0;
  {
    RecordWriter writer(path, testing::full_header(1));
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (i == 500) {
        writer.flush();
        start = writer.bytes_flushed();
      }
      writer.write(records[i]);
      if (i == 500) {
        writer.flush();
        end = writer.bytes_flushed();
      }
    }
  }
  const std::string good = testing::read_bytes(path);
  const std::string bad_path = dir.file("bad.ehsrec");
  for (const unsigned mask : {0xFFU, 0x01U, 0x80U}) {
    for (std::uint64_t at = start; at < end; ++at) {
      SCOPED_TRACE("byte " + std::to_string(at) + " xor " + std::to_string(mask));
      std::string bad = good;
      bad[at] = static_cast<char>(static_cast<unsigned char>(bad[at]) ^ mask);
      testing::write_bytes(bad_path, bad);
      const RecordingError e = read_error(bad_path);
      EXPECT_EQ(e.file(), bad_path);
      EXPECT_EQ(e.offset(), start);
      EXPECT_TRUE(contains(e.what(), bad_path + ": offset " + std::to_string(start) + ": "))
          << e.what();
      EXPECT_TRUE(contains(e.what(), "corrupt")) << e.what();
    }
  }
}

TEST(RecordingCorruption, ACrcMismatchQuotesBothValues) {
  testing::ScratchDir dir;
  const std::string path = dir.file("crc.ehsrec");
  std::string bytes = preamble() + frame(header_record());
  const std::uint64_t start = bytes.size();
  bytes += frame(testing::sensor_records(1, 0.001)[0]);
  bytes[bytes.size() - 1] = static_cast<char>(bytes[bytes.size() - 1] ^ 0x10);
  testing::write_bytes(path, bytes);
  const RecordingError e = read_error(path);
  EXPECT_EQ(e.offset(), start);
  EXPECT_TRUE(contains(e.problem(), "CRC mismatch (stored 0x")) << e.what();
  EXPECT_TRUE(contains(e.problem(), ", computed 0x")) << e.what();
}

TEST(RecordingCorruption, ADamagedHeaderIsAnErrorAtOffsetEight) {
  testing::ScratchDir dir;
  const std::string path = dir.file("h.ehsrec");
  { RecordWriter writer(path, testing::full_header(1)); }
  std::string bytes = testing::read_bytes(path);
  bytes[format::kPreambleBytes + 5] = static_cast<char>(bytes[format::kPreambleBytes + 5] ^ 0x04);
  testing::write_bytes(path, bytes);
  try {
    RecordReader reader(path);
    FAIL() << "expected RecordingError";
  } catch (const RecordingError& e) {
    EXPECT_EQ(e.offset(), format::kPreambleBytes);
    EXPECT_TRUE(contains(e.problem(), "CRC mismatch")) << e.what();
  }
}

TEST(RecordingCorruption, BadMagicIsNotARecording) {
  testing::ScratchDir dir;
  const std::string path = dir.file("text.csv");
  testing::write_bytes(path, "t,x1\n0,0\n");
  const RecordingError e = read_error(path);
  EXPECT_EQ(e.offset(), 0U);
  EXPECT_EQ(e.problem(),
            "not an EHS recording: the file starts with bytes [74 2c 78 31 0a 30], expected "
            "'EHSREC'");
}

TEST(RecordingCorruption, AShortForeignFileIsNotARecordingEither) {
  testing::ScratchDir dir;
  const std::string path = dir.file("x");
  testing::write_bytes(path, "EX");
  EXPECT_TRUE(contains(read_error(path).problem(), "not an EHS recording")) << path;
}

TEST(RecordingCorruption, AnUnsupportedVersionIsNamed) {
  testing::ScratchDir dir;
  const std::string path = dir.file("v2.ehsrec");
  { RecordWriter writer(path, Header{}); }
  std::string bytes = testing::read_bytes(path);
  bytes[6] = 2;
  testing::write_bytes(path, bytes);
  const RecordingError e = read_error(path);
  EXPECT_EQ(e.offset(), 6U);
  EXPECT_EQ(e.problem(),
            "recording format version 2 is not supported (this build reads version 1)");
}

TEST(RecordingCorruption, AnEmptyFileIsAnError) {
  testing::ScratchDir dir;
  const std::string path = dir.file("empty.ehsrec");
  testing::write_bytes(path, "");
  const RecordingError e = read_error(path);
  EXPECT_EQ(e.offset(), 0U);
  EXPECT_TRUE(contains(e.what(), path + ": offset 0: empty file (0 bytes)")) << e.what();
}

TEST(RecordingCorruption, MissingAndUnreadableFilesAreErrors) {
  testing::ScratchDir dir;
  const std::string missing = dir.file("nope.ehsrec");
  EXPECT_EQ(read_error(missing).problem(), "cannot open: No such file or directory");
  EXPECT_EQ(read_error(dir.path()).problem(), "cannot read: Is a directory");
}

TEST(RecordingCorruption, TheFirstRecordMustBeTheHeader) {
  testing::ScratchDir dir;
  const std::string path = dir.file("noheader.ehsrec");
  testing::write_bytes(path, preamble() + frame(testing::sensor_records(1, 0.001)[0]));
  const RecordingError e = read_error(path);
  EXPECT_EQ(e.offset(), format::kPreambleBytes);
  EXPECT_EQ(e.problem(), "the first record is a 'sensor' record, expected the header");
}

TEST(RecordingCorruption, ASecondHeaderIsAnError) {
  testing::ScratchDir dir;
  const std::string path = dir.file("two.ehsrec");
  const std::string first = preamble() + frame(header_record());
  testing::write_bytes(path, first + frame(header_record()));
  const RecordingError e = read_error(path);
  EXPECT_EQ(e.offset(), first.size());
  EXPECT_TRUE(contains(e.problem(), "a second header record")) << e.what();
}

TEST(RecordingCorruption, LengthPrefixesThatNoWriterProducesAreErrors) {
  testing::ScratchDir dir;
  const std::string path = dir.file("len.ehsrec");
  const std::string head = preamble() + frame(header_record());
  auto problem_with = [&](const std::string& tail) {
    testing::write_bytes(path, head + tail);
    const RecordingError e = read_error(path);
    EXPECT_EQ(e.offset(), head.size());
    return e.problem();
  };
  EXPECT_EQ(problem_with(std::string(1, '\0') + "xxxx"), "corrupt record: zero length");
  EXPECT_EQ(problem_with("\xFF\xFF\xFF\xFF\xFF\x01"),
            "corrupt length prefix: longer than 5 bytes");
  std::string big;
  format::append_varint32(format::kMaxRecordBytes + 1, big);
  EXPECT_EQ(problem_with(big + "x"),
            "corrupt length prefix: 1048577 bytes exceeds the record limit of 1048576");
}

TEST(RecordingCorruption, AValidFrameThatIsNotARecordIsAnError) {
  testing::ScratchDir dir;
  const std::string path = dir.file("garbage.ehsrec");
  const std::string head = preamble() + frame(header_record());
  std::string payload = "\x0A\x7F";  // field 1, length 127, but nothing follows
  std::string bad;
  format::append_frame(payload, bad);
  testing::write_bytes(path, head + bad);
  const RecordingError e = read_error(path);
  EXPECT_EQ(e.offset(), head.size());
  EXPECT_TRUE(contains(e.problem(), "has a valid CRC but does not parse as ehs.recording.Record"))
      << e.what();
}

TEST(RecordingCorruption, ARecordOfAnUnknownKindIsSkippedAndReported) {
  // A newer writer's record type: field 99 of the envelope, varint 1.
  testing::ScratchDir dir;
  const std::string path = dir.file("newer.ehsrec");
  std::string unknown;
  format::append_frame(std::string("\x98\x06\x01", 3), unknown);
  const auto sensors = testing::sensor_records(2, 0.001);
  testing::write_bytes(path,
                       preamble() + frame(header_record()) + frame(sensors[0]) + unknown +
                           frame(sensors[1]));
  const Recording rec = read_recording(path);
  EXPECT_EQ(rec.records.size(), 2U);
  EXPECT_EQ(rec.unknown_records, 1U);
  EXPECT_EQ(rec.warning, path +
                             ": 1 records of a kind this build does not know were skipped "
                             "(written by a newer version?).");
}

}  // namespace
}  // namespace ehs::recording
