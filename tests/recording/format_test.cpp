// Byte-level pieces of the format: CRC, varint, preamble, kind names.
#include <gtest/gtest.h>

#include <string>

#include "recording/record_format.h"
#include "recording/record_kind.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording {
namespace {

TEST(RecordFormat, Crc32IsTheIeeeCheckValue) {
  // The standard check value of CRC-32/ISO-HDLC (zlib, gzip, PNG).
  EXPECT_EQ(format::crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(format::crc32(""), 0U);
}

TEST(RecordFormat, Varint32MatchesProtobufEncoding) {
  std::string out;
  format::append_varint32(1, out);
  EXPECT_EQ(out, std::string("\x01", 1));
  out.clear();
  format::append_varint32(300, out);  // the Protobuf documentation's example
  EXPECT_EQ(out, std::string("\xAC\x02", 2));
  out.clear();
  format::append_varint32(0xFFFFFFFFU, out);
  EXPECT_EQ(out, std::string("\xFF\xFF\xFF\xFF\x0F", 5));
}

TEST(RecordFormat, PreambleIsMagicThenLittleEndianVersion) {
  std::string out;
  format::append_preamble(out);
  ASSERT_EQ(out.size(), format::kPreambleBytes);
  EXPECT_EQ(out.substr(0, 6), "EHSREC");
  EXPECT_EQ(static_cast<unsigned char>(out[6]), format::kVersion & 0xFFU);
  EXPECT_EQ(static_cast<unsigned char>(out[7]), format::kVersion >> 8U);
}

TEST(RecordFormat, FrameIsLengthPayloadCrc) {
  const std::string payload = "abc";
  std::string out;
  format::append_frame(payload, out);
  ASSERT_EQ(out.size(), 1 + payload.size() + format::kCrcBytes);
  EXPECT_EQ(out[0], 3);
  EXPECT_EQ(out.substr(1, 3), payload);
  EXPECT_EQ(format::read_le32(reinterpret_cast<const unsigned char*>(out.data() + 4)),
            format::crc32(payload));
}

TEST(RecordKind, EveryKindHasANameThatMapsBack) {
  const auto records = testing::one_of_each_kind(1);
  ASSERT_EQ(records.size(), data_kind_names().size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::string_view name = kind_name(records[i]);
    EXPECT_EQ(name, data_kind_names()[i]);
    EXPECT_NE(name, "unknown");
    const auto kind = kind_from_name(name);
    ASSERT_TRUE(kind.has_value()) << name;
    EXPECT_EQ(*kind, records[i].kind_case());
  }
  EXPECT_FALSE(kind_from_name("bogus").has_value());
  EXPECT_EQ(kind_name(Record{}), "unknown");
}

TEST(RecordKind, SampleTimeIsTheRecordsT) {
  for (const Record& r : testing::one_of_each_kind(3)) {
    const auto t = sample_time_s(r);
    ASSERT_TRUE(t.has_value()) << kind_name(r);
    // A KindCase value is the field number of its oneof member.
    const auto* kind = r.GetDescriptor()->FindFieldByNumber(static_cast<int>(r.kind_case()));
    const auto* sub = &r.GetReflection()->GetMessage(r, kind);
    const auto* tf = sub->GetDescriptor()->FindFieldByName("t");
    ASSERT_NE(tf, nullptr) << kind_name(r);
    EXPECT_EQ(*t, sub->GetReflection()->GetDouble(*sub, tf)) << kind_name(r);
  }
  Record header;
  header.mutable_header();
  EXPECT_FALSE(sample_time_s(header).has_value());
  Record without_t;
  without_t.mutable_sensor()->set_x1(1.0);
  EXPECT_FALSE(sample_time_s(without_t).has_value());
}

}  // namespace
}  // namespace ehs::recording
