// The bytes the writer lays down, checked against the spec (https://mcap.dev/spec) with an
// independent record walker and a bitwise CRC: header, chunk, message index, data end, summary,
// summary offsets, footer.
#include <gtest/gtest.h>

#include <cstring>

#include "mcap_test_util.hpp"

namespace mwd::mcap {
namespace {

using test::Bytes;
using test::le;

class McapLayoutTest : public ::testing::Test {
 protected:
  // One schema, one channel, two messages, uncompressed.
  Bytes write_small(const std::string& profile, bool crc = true) {
    const std::string path = dir_.file("small.mcap");
    WriterOptions o;
    o.profile = profile;
    o.library = "mwd";
    o.compression = Compression::kNone;
    o.crc = crc;
    auto w = Writer::open(path, o);
    EXPECT_TRUE(w.ok());
    EXPECT_EQ(*w.value().add_schema("mwd::idl::RawSample", "omgidl", "IDL"), 1);
    EXPECT_EQ(*w.value().add_channel(1, "/raw", "cdr", {{"k", "v"}}), 1);
    const std::uint8_t d1[3] = {0xAA, 0xBB, 0xCC};
    const std::uint8_t d2[1] = {0x11};
    EXPECT_TRUE(w.value().write({1, 7, 0x0102030405060708ULL, 0x1112131415161718ULL, d1, 3}).ok());
    EXPECT_TRUE(w.value().write({1, 8, 0x0102030405060709ULL, 5, d2, 1}).ok());
    EXPECT_TRUE(w.value().close().ok());
    return test::read_bytes(path);
  }
  test::TempDir dir_;
};

TEST_F(McapLayoutTest, starts_with_magic_and_the_header_record) {
  // GIVEN a file written with profile "ros2" and library "mwd"
  const Bytes b = write_small("ros2");
  // THEN it starts with the magic, then opcode 0x01, length 4+4+4+3 = 15, the two strings
  const Bytes want = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n',     // magic
                      0x01, 15,  0,   0,   0,   0,   0,    0,    0,  // Header, content length
                      4,    0,   0,   0,   'r', 'o', 's',  '2',      // profile
                      3,    0,   0,   0,   'm', 'w', 'd'};           // library
  ASSERT_GE(b.size(), want.size());
  EXPECT_EQ(Bytes(b.begin(), b.begin() + static_cast<long>(want.size())), want);
  // AND it ends with the magic
  EXPECT_EQ(Bytes(b.end() - 8, b.end()), Bytes(want.begin(), want.begin() + 8));
}

TEST_F(McapLayoutTest, data_section_holds_schema_channel_chunk_indexes_and_data_end) {
  // GIVEN the small file
  const Bytes b = write_small("");
  // WHEN its records are walked from after the magic
  const auto records = test::walk_records(b, 8, b.size() - 8);
  // THEN the data section is Header, Schema, Channel, Chunk, MessageIndex, DataEnd
  ASSERT_GE(records.size(), 6U);
  const std::uint8_t ops[] = {0x01, 0x03, 0x04, 0x06, 0x07, 0x0F};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(records[i].opcode, ops[i]) << "record " << i;

  // Schema: id 1, name, encoding, data (uint32-prefixed)
  std::size_t p = records[1].offset + 9;
  EXPECT_EQ(le(b, p, 2), 1U);
  EXPECT_EQ(le(b, p + 2, 4), 19U);
  EXPECT_EQ(
      std::string(b.begin() + static_cast<long>(p + 6), b.begin() + static_cast<long>(p + 25)),
      "mwd::idl::RawSample");
  // Channel: id 1, schema 1, topic "/raw", encoding "cdr", metadata map {k: v} of 10 bytes
  p = records[2].offset + 9;
  EXPECT_EQ(le(b, p, 2), 1U);
  EXPECT_EQ(le(b, p + 2, 2), 1U);
  EXPECT_EQ(le(b, p + 4, 4), 4U);
  EXPECT_EQ(le(b, p + 12, 4), 3U);
  EXPECT_EQ(le(b, p + 19, 4), 10U);
  EXPECT_EQ(records[2].length, 2U + 2 + 8 + 7 + 4 + 10);

  // Chunk: start/end time, uncompressed size and CRC, compression "", records
  const std::size_t c = records[3].offset + 9;
  EXPECT_EQ(le(b, c, 8), 0x0102030405060708ULL);
  EXPECT_EQ(le(b, c + 8, 8), 0x0102030405060709ULL);
  const std::uint64_t uncompressed = le(b, c + 16, 8);
  EXPECT_EQ(uncompressed, (9U + 22 + 3) + (9U + 22 + 1));
  EXPECT_EQ(le(b, c + 28, 4), 0U);  // compression: empty string
  EXPECT_EQ(le(b, c + 32, 8), uncompressed);
  const std::size_t rec = c + 40;
  EXPECT_EQ(le(b, c + 24, 4), test::reference_crc32(b.data() + rec, uncompressed));
  // The first record inside: Message, channel 1, sequence 7, log and publish time, data
  EXPECT_EQ(b[rec], 0x05);
  EXPECT_EQ(le(b, rec + 1, 8), 25U);
  EXPECT_EQ(le(b, rec + 9, 2), 1U);
  EXPECT_EQ(le(b, rec + 11, 4), 7U);
  EXPECT_EQ(le(b, rec + 15, 8), 0x0102030405060708ULL);
  EXPECT_EQ(le(b, rec + 23, 8), 0x1112131415161718ULL);
  EXPECT_EQ(Bytes(b.begin() + static_cast<long>(rec + 31), b.begin() + static_cast<long>(rec + 34)),
            (Bytes{0xAA, 0xBB, 0xCC}));

  // MessageIndex: channel 1, two (log time, offset in the uncompressed records) pairs
  const std::size_t mi = records[4].offset + 9;
  EXPECT_EQ(le(b, mi, 2), 1U);
  EXPECT_EQ(le(b, mi + 2, 4), 32U);
  EXPECT_EQ(le(b, mi + 6, 8), 0x0102030405060708ULL);
  EXPECT_EQ(le(b, mi + 14, 8), 0U);
  EXPECT_EQ(le(b, mi + 22, 8), 0x0102030405060709ULL);
  EXPECT_EQ(le(b, mi + 30, 8), 34U);

  // DataEnd: the CRC of every byte before it
  EXPECT_EQ(records[5].length, 4U);
  EXPECT_EQ(le(b, records[5].offset + 9, 4), test::reference_crc32(b.data(), records[5].offset));
}

TEST_F(McapLayoutTest, summary_footer_and_offsets_point_at_the_right_bytes) {
  // GIVEN the small file
  const Bytes b = write_small("");
  // WHEN the footer is read (the 29-byte record before the trailing magic)
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], 0x02);
  EXPECT_EQ(le(b, footer + 1, 8), 20U);
  const std::size_t summary_start = le(b, footer + 9, 8);
  const std::size_t offsets_start = le(b, footer + 17, 8);
  // THEN the summary CRC covers summary start .. the footer's summary_offset_start field
  EXPECT_EQ(le(b, footer + 25, 4),
            test::reference_crc32(b.data() + summary_start, footer + 25 - summary_start));
  // AND the summary is grouped: Schema, Channel, Statistics, ChunkIndex
  const auto summary = test::walk_records(b, summary_start, offsets_start);
  ASSERT_EQ(summary.size(), 4U);
  EXPECT_EQ(summary[0].opcode, 0x03);
  EXPECT_EQ(summary[1].opcode, 0x04);
  EXPECT_EQ(summary[2].opcode, 0x0B);
  EXPECT_EQ(summary[3].opcode, 0x08);
  // Statistics: 2 messages, 1 schema, 1 channel, 0 attachments, 0 metadata, 1 chunk, times,
  // channel 1 -> 2
  const std::size_t st = summary[2].offset + 9;
  EXPECT_EQ(le(b, st, 8), 2U);
  EXPECT_EQ(le(b, st + 8, 2), 1U);
  EXPECT_EQ(le(b, st + 10, 4), 1U);
  EXPECT_EQ(le(b, st + 14, 4), 0U);
  EXPECT_EQ(le(b, st + 18, 4), 0U);
  EXPECT_EQ(le(b, st + 22, 4), 1U);
  EXPECT_EQ(le(b, st + 26, 8), 0x0102030405060708ULL);
  EXPECT_EQ(le(b, st + 34, 8), 0x0102030405060709ULL);
  EXPECT_EQ(le(b, st + 42, 4), 10U);
  EXPECT_EQ(le(b, st + 46, 2), 1U);
  EXPECT_EQ(le(b, st + 48, 8), 2U);
  // ChunkIndex: points at the Chunk record and its message index
  const auto data = test::walk_records(b, 8, summary_start);
  const std::size_t ci = summary[3].offset + 9;
  EXPECT_EQ(le(b, ci + 16, 8), data[3].offset);
  EXPECT_EQ(le(b, ci + 24, 8), 9 + data[3].length);
  EXPECT_EQ(le(b, ci + 32, 4), 10U);  // map of one (channel, offset)
  EXPECT_EQ(le(b, ci + 36, 2), 1U);
  EXPECT_EQ(le(b, ci + 38, 8), data[4].offset);
  EXPECT_EQ(le(b, ci + 46, 8), 9 + data[4].length);
  // AND one SummaryOffset per group, each with the group's start and length
  const auto offsets = test::walk_records(b, offsets_start, footer);
  ASSERT_EQ(offsets.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    const std::size_t o = offsets[i].offset + 9;
    EXPECT_EQ(offsets[i].opcode, 0x0E);
    EXPECT_EQ(b[o], summary[i].opcode);
    EXPECT_EQ(le(b, o + 1, 8), summary[i].offset);
    EXPECT_EQ(le(b, o + 9, 8), 9 + summary[i].length);
  }
}

TEST_F(McapLayoutTest, writes_zero_crcs_when_crc_is_off) {
  // GIVEN a file written with crc = false
  const Bytes b = write_small("", false);
  const auto records = test::walk_records(b, 8, b.size() - 8);
  ASSERT_GE(records.size(), 6U);
  // THEN the chunk CRC, the data end CRC and the summary CRC are all zero
  EXPECT_EQ(le(b, records[3].offset + 9 + 24, 4), 0U);
  EXPECT_EQ(le(b, records[5].offset + 9, 4), 0U);
  EXPECT_EQ(le(b, b.size() - 8 - 4, 4), 0U);
  // AND the reader still reads it without complaint
  auto reader = Reader::open(dir_.file("small.mcap"));
  ASSERT_TRUE(reader.ok());
  EXPECT_TRUE(reader->problems().empty());
  EXPECT_EQ(test::read_all(reader.value()).size(), 2U);
}

}  // namespace
}  // namespace mwd::mcap
