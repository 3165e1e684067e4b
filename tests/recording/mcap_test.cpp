// The MCAP writer and reader (recording/mcap/) against the specification's
// rules, and the reader against every kind of bad file: one clear error or
// warning, never a crash or a hang.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "recording/mcap/mcap_reader.h"
#include "recording/mcap/mcap_writer.h"
#include "recording/recording_error.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording::mcap {
namespace {

using recording::testing::read_bytes;
using recording::testing::ScratchDir;
using recording::testing::write_bytes;

constexpr std::uint64_t kMs = 1000000;

std::string payload(int i) { return "payload-" + std::to_string(i); }

// Two channels, `n` messages each at 1 ms, metadata and an attachment.
void write_sample(const std::string& path, int n, WriterOptions o = {}) {
  McapWriter w(path, o);
  const auto s = w.add_schema("pkg/msg/A", "ros2msg", "float64 x\n");
  const auto a = w.add_channel(s, "ehs/a", "cdr", {{"k", "v"}});
  const auto b = w.add_channel(s, "ehs/b", "cdr");
  w.add_metadata("run", {{"source", "test"}, {"label", "sample"}});
  w.add_attachment("scenario.pbtxt", "text/plain", "name: \"x\"\n", 1, 2);
  for (int i = 0; i < n; ++i) {
    w.write(a, static_cast<std::uint64_t>(i) * kMs, static_cast<std::uint64_t>(i) * kMs + 7,
            payload(i));
    w.write(b, static_cast<std::uint64_t>(i) * kMs, 0, payload(-i));
  }
  w.close();
}

std::string error_of(const std::string& path) {
  try {
    (void)read_mcap(path);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "";
}

TEST(Mcap, CrcIsIeee) { EXPECT_EQ(crc32("123456789"), 0xCBF43926U); }

TEST(Mcap, RoundTripEveryRecordKind) {
  for (const Compression c : {Compression::kZstd, Compression::kNone}) {
    ScratchDir dir;
    WriterOptions o;
    o.compression = c;
    o.flush.max_records = 50;  // several chunks
    write_sample(dir.file("a.mcap"), 200, o);
    const McapFile f = read_mcap(dir.file("a.mcap"));
    EXPECT_TRUE(f.complete);
    EXPECT_EQ(f.warning, "");
    ASSERT_EQ(f.schemas.size(), 1U);
    EXPECT_EQ(f.schemas.at(1).name, "pkg/msg/A");
    EXPECT_EQ(f.schemas.at(1).data, "float64 x\n");
    ASSERT_EQ(f.channels.size(), 2U);
    EXPECT_EQ(f.channels.at(1).topic, "ehs/a");
    EXPECT_EQ(f.channels.at(1).metadata.at("k"), "v");
    EXPECT_EQ(f.chunks, 8U);
    ASSERT_EQ(f.messages.size(), 400U);
    for (int i = 0; i < 200; ++i) {
      const Message& m = f.messages[static_cast<std::size_t>(2 * i)];
      EXPECT_EQ(m.channel_id, 1);
      EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i));
      EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(i) * kMs);
      EXPECT_EQ(m.publish_time_ns, static_cast<std::uint64_t>(i) * kMs + 7);
      EXPECT_EQ(m.data, payload(i));
      EXPECT_EQ(f.messages[static_cast<std::size_t>(2 * i + 1)].data, payload(-i));
    }
    ASSERT_EQ(f.metadata.size(), 1U);
    EXPECT_EQ(f.metadata_named("run")->entries.at("label"), "sample");
    ASSERT_NE(f.attachment_named("scenario.pbtxt"), nullptr);
    EXPECT_EQ(f.attachment_named("scenario.pbtxt")->data, "name: \"x\"\n");
    EXPECT_EQ(f.attachment_named("scenario.pbtxt")->create_time_ns, 2U);
  }
}

TEST(Mcap, SummaryAgreesWithTheData) {
  ScratchDir dir;
  WriterOptions o;
  o.flush.max_records = 64;
  write_sample(dir.file("a.mcap"), 100, o);
  const McapFile f = read_mcap(dir.file("a.mcap"));
  ASSERT_TRUE(f.summary);
  EXPECT_EQ(f.summary->message_count, 200U);
  EXPECT_EQ(f.summary->channel_message_counts.at(1), 100U);
  EXPECT_EQ(f.summary->channel_message_counts.at(2), 100U);
  EXPECT_EQ(f.summary->message_start_time_ns, 0U);
  EXPECT_EQ(f.summary->message_end_time_ns, 99 * kMs);
  EXPECT_EQ(f.summary->chunk_count, f.chunks);
  EXPECT_EQ(f.summary->schema_count, 1U);
  EXPECT_EQ(f.summary->channel_count, 2U);
  EXPECT_EQ(f.summary->metadata_count, 1U);
  EXPECT_EQ(f.summary->attachment_count, 1U);
}

TEST(Mcap, ZstdIsSmallerThanNone) {
  ScratchDir dir;
  WriterOptions none;
  none.compression = Compression::kNone;
  write_sample(dir.file("z.mcap"), 2000);
  write_sample(dir.file("n.mcap"), 2000, none);
  EXPECT_LT(read_bytes(dir.file("z.mcap")).size() * 2, read_bytes(dir.file("n.mcap")).size());
}

TEST(Mcap, ChunkClosesOnLogTimeSpan) {
  ScratchDir dir;
  WriterOptions o;
  o.flush.max_records = 1000000;
  o.flush.max_sample_time_s = 0.010;  // 10 ms of log time per chunk
  write_sample(dir.file("a.mcap"), 100, o);
  EXPECT_EQ(read_mcap(dir.file("a.mcap")).chunks, 10U);
}

// A killed writer: everything flushed before the kill reads back, the open
// chunk is lost, and one warning says so.
TEST(Mcap, FileWithoutSummaryReadsItsCompleteChunks) {
  ScratchDir dir;
  const std::string path = dir.file("killed.mcap");
  {
    WriterOptions o;
    o.flush.max_records = 10;
    auto* w = new McapWriter(path, o);  // never closed: as after kill -9
    const auto s = w->add_schema("pkg/msg/A", "ros2msg", "float64 x\n");
    const auto c = w->add_channel(s, "ehs/a", "cdr");
    for (int i = 0; i < 25; ++i) w->write(c, static_cast<std::uint64_t>(i) * kMs, 0, payload(i));
    // The copy on disk now: two chunks of 10, five messages still buffered.
    const std::string on_disk = read_bytes(path);
    write_bytes(path + ".copy", on_disk);
    // Leak the writer on purpose (its destructor would close the file).
    (void)w;
  }
  const McapFile f = read_mcap(path + ".copy");
  EXPECT_FALSE(f.complete);
  EXPECT_FALSE(f.summary);
  EXPECT_EQ(f.messages.size(), 20U);
  EXPECT_EQ(f.chunks, 2U);
  EXPECT_NE(f.warning.find("incomplete recording"), std::string::npos) << f.warning;
  EXPECT_NE(f.warning.find("20 messages in the 2 complete chunks"), std::string::npos) << f.warning;
}

TEST(Mcap, TruncatedAnywhereGivesTheCompleteChunksAndOneWarning) {
  ScratchDir dir;
  WriterOptions o;
  o.flush.max_records = 20;
  write_sample(dir.file("a.mcap"), 100, o);
  const std::string bytes = read_bytes(dir.file("a.mcap"));
  std::uint64_t previous = 0;
  for (std::size_t cut = 8 + 30; cut < bytes.size(); cut += 97) {
    write_bytes(dir.file("t.mcap"), bytes.substr(0, cut));
    const McapFile f = read_mcap(dir.file("t.mcap"));
    EXPECT_FALSE(f.complete);
    EXPECT_NE(f.warning, "") << cut;
    EXPECT_EQ(f.messages.size() % 20, 0U) << "whole chunks only, cut at " << cut;
    EXPECT_GE(f.messages.size(), previous);
    previous = f.messages.size();
  }
  EXPECT_EQ(previous, 200U);
}

TEST(Mcap, NotMcapAtAll) {
  ScratchDir dir;
  write_bytes(dir.file("a.csv"), "t,x\n0,1\n");
  EXPECT_NE(error_of(dir.file("a.csv")).find("not an MCAP file: it starts with bytes [74 2c 78"),
            std::string::npos)
      << error_of(dir.file("a.csv"));
  write_bytes(dir.file("empty"), "");
  EXPECT_NE(error_of(dir.file("empty")).find("empty file"), std::string::npos);
  EXPECT_NE(error_of(dir.file("missing")).find("cannot open"), std::string::npos);
}

TEST(Mcap, NamedPipeIsRefusedWithoutBlocking) {
  ScratchDir dir;
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  EXPECT_NE(error_of(dir.file("fifo")).find("not a regular file (a named pipe)"), std::string::npos);
  EXPECT_NE(error_of(dir.path()).find("a directory"), std::string::npos);
}

// Every single flipped byte of a closed file: an error naming the problem
// (CRCs cover data, chunks, attachments and summary), never a crash.
TEST(Mcap, EveryFlippedByteIsDetected) {
  for (const Compression c : {Compression::kZstd, Compression::kNone}) {
    ScratchDir dir;
    WriterOptions o;
    o.compression = c;
    o.flush.max_records = 16;
    write_sample(dir.file("a.mcap"), 40, o);
    const std::string bytes = read_bytes(dir.file("a.mcap"));
    int detected = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      std::string bad = bytes;
      bad[i] = static_cast<char>(bad[i] ^ 0x10);
      std::string what;
      try {
        const McapFile f = parse_mcap(bad, "bad.mcap");
        what = f.warning;
      } catch (const RecordingError& e) {
        what = e.what();
      }
      if (!what.empty()) ++detected;
      // The footer's summary_offset_start and the summary-offset records'
      // group fields are informational (the reader scans the file): the CRC
      // catches the latter, the former is covered by the summary CRC.
      EXPECT_FALSE(what.empty()) << "byte " << i << " of " << bytes.size() << " flipped unnoticed";
    }
    EXPECT_EQ(detected, static_cast<int>(bytes.size()));
  }
}

TEST(Mcap, HugeLengthIsAnErrorNotAnAllocation) {
  ScratchDir dir;
  write_sample(dir.file("a.mcap"), 10, WriterOptions{});
  std::string bytes = read_bytes(dir.file("a.mcap"));
  // The schema record's length (right after magic and header) set to 2^62.
  const std::size_t header_len = static_cast<unsigned char>(bytes[9]);
  const std::size_t schema = 8 + 9 + header_len;
  ASSERT_EQ(bytes[schema], static_cast<char>(Op::kSchema));
  for (int i = 0; i < 8; ++i) bytes[schema + 1 + static_cast<std::size_t>(i)] = (i == 7) ? '\x40' : '\0';
  write_bytes(dir.file("huge.mcap"), bytes);
  EXPECT_NE(error_of(dir.file("huge.mcap")).find("runs past the end of the file"), std::string::npos)
      << error_of(dir.file("huge.mcap"));
  // A chunk claiming 2^40 uncompressed bytes is refused before allocating.
  McapFile none;
  const std::string good = read_bytes(dir.file("a.mcap"));
  ReadLimits small;
  small.max_chunk_bytes = 16;
  try {
    (void)parse_mcap(good, "a.mcap", small);
    ADD_FAILURE() << "chunk above the limit accepted";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit"), std::string::npos) << e.what();
  }
}

TEST(Mcap, WriterRefusesUnknownChannel) {
  ScratchDir dir;
  McapWriter w(dir.file("a.mcap"), {});
  EXPECT_THROW(w.write(3, 0, 0, "x"), std::invalid_argument);
  EXPECT_THROW(w.add_channel(9, "t", "cdr"), std::invalid_argument);
}

}  // namespace
}  // namespace ehs::recording::mcap
