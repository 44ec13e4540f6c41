// Damaged input: truncation at many cut points, a flipped byte in a chunk or in the summary,
// garbage after the magic, files that are not MCAP, and recovery into a valid file.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mcap_test_util.hpp"
#include "mwd/mcap/mcap_recover.hpp"

namespace mwd::mcap {
namespace {

using test::Bytes;
using test::ReadMessage;

bool any_problem_contains(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

class McapDamageTest : public ::testing::TestWithParam<Compression> {
 protected:
  WriterOptions options() const {
    WriterOptions o;
    o.compression = GetParam();
    return o;
  }
  test::TempDir dir_;
};

TEST_P(McapDamageTest, a_chunk_declaring_an_implausible_size_is_skipped_not_allocated) {
  // GIVEN a file of 10 chunks, cut after the 10th (no summary: the reader scans), whose first
  // chunk claims 4 GB of records in a few hundred compressed bytes
  const std::string path = dir_.file("whole.mcap");
  std::vector<ReadMessage> expected;
  const auto chunk_ends = test::write_sample(path, options(), 400, 40, &expected);
  ASSERT_EQ(chunk_ends.size(), 10U);
  Bytes bytes = test::read_bytes(path);
  bytes.resize(static_cast<std::size_t>(chunk_ends.back()));
  const auto records = test::walk_records(bytes, 8, bytes.size());
  const auto chunk = std::find_if(records.begin(), records.end(),
                                  [](const test::RawRecord& r) { return r.opcode == 0x06; });
  ASSERT_NE(chunk, records.end());
  const std::size_t size_field = chunk->offset + 9 + 16;  // after start and end time
  const std::uint64_t claimed = 4000000000ULL;
  for (int i = 0; i < 8; ++i) {
    bytes[size_field + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(claimed >> (8 * i));
  }
  const std::string damaged = dir_.file("damaged.mcap");
  test::write_bytes(damaged, bytes);
  // WHEN it is read
  auto reader = Reader::open(damaged);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  const auto read = test::read_all(reader.value());
  // THEN that chunk is reported and skipped, and the other nine are read (an uncompressed
  // chunk's size must equal its data's; a compressed one may not claim 1024 times its data)
  const std::string reason = GetParam() == Compression::kNone ? "declares" : "1024 times";
  bool reported = false;
  for (const auto& problem : reader.value().problems()) {
    reported = reported || problem.find(reason) != std::string::npos;
  }
  EXPECT_TRUE(reported);
  EXPECT_EQ(read.size(), expected.size() - 40);
}

TEST_P(McapDamageTest, truncated_file_keeps_every_chunk_completed_before_the_cut) {
  // GIVEN a file of 400 messages flushed every 40 (10 chunks), and the end offset of each chunk
  const std::string path = dir_.file("whole.mcap");
  std::vector<ReadMessage> expected;
  const auto chunk_ends = test::write_sample(path, options(), 400, 40, &expected);
  ASSERT_EQ(chunk_ends.size(), 10U);
  const Bytes whole = test::read_bytes(path);

  // WHEN it is cut at many points: every 97 bytes, and around every chunk end
  std::vector<std::size_t> cuts;
  for (std::size_t n = 0; n < whole.size(); n += 97) cuts.push_back(n);
  for (std::uint64_t end : chunk_ends) {
    for (int d : {-1, 0, 1})
      cuts.push_back(static_cast<std::size_t>(static_cast<long long>(end) + d));
  }
  const std::string cut_path = dir_.file("cut.mcap");
  for (std::size_t cut : cuts) {
    test::write_bytes(cut_path, whole, cut);
    auto reader = Reader::open(cut_path);
    if (cut < 8) {
      // THEN a file shorter than the magic is refused as not MCAP
      EXPECT_EQ(reader.status().code(), core::StatusCode::kInvalidArgument) << "cut " << cut;
      continue;
    }
    ASSERT_TRUE(reader.ok()) << "cut " << cut << ": " << reader.status().message();
    // THEN the reader lists the truncation and reads every chunk that ended before the cut,
    // message for message as written
    const std::size_t complete_chunks = std::count_if(chunk_ends.begin(), chunk_ends.end(),
                                                      [&](std::uint64_t e) { return e <= cut; });
    const auto got = test::read_all(reader.value());
    ASSERT_GE(got.size(), complete_chunks * 40) << "cut " << cut;
    ASSERT_LE(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << "cut " << cut;
    EXPECT_EQ(reader->info().message_count, got.size()) << "cut " << cut;
    EXPECT_FALSE(reader->info().has_summary);
    EXPECT_FALSE(reader->problems().empty()) << "cut " << cut;
  }
}

TEST_P(McapDamageTest, flipped_byte_in_a_chunk_skips_that_chunk_only) {
  // GIVEN 10 chunks of 40 messages; one byte of the third chunk's records flipped
  const std::string path = dir_.file("flip.mcap");
  std::vector<ReadMessage> expected;
  const auto chunk_ends = test::write_sample(path, options(), 400, 40, &expected);
  Bytes b = test::read_bytes(path);
  const auto records = test::walk_records(b, chunk_ends[1], chunk_ends[2]);
  ASSERT_EQ(records.front().opcode, 0x06);
  // The records field starts after 40 bytes of fields and the compression name.
  const std::size_t name_size = std::string(compression_name(GetParam())).size();
  const std::size_t data_start = records.front().offset + 9 + 40 + name_size;
  const std::size_t data_size = records.front().length - 40 - name_size;
  ASSERT_EQ(test::le(b, data_start - 8, 8), data_size);
  b[data_start + data_size / 2] ^= 0x5A;
  test::write_bytes(path, b);

  // WHEN it is read (the summary itself is intact)
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  EXPECT_TRUE(reader->info().has_summary);
  const auto got = test::read_all(reader.value());

  // THEN the damaged chunk is reported with its offset and skipped; the other 360 are read
  EXPECT_EQ(reader->chunks_skipped(), 1U);
  EXPECT_EQ(reader->chunks_read(), 9U);
  EXPECT_TRUE(any_problem_contains(reader->problems(),
                                   "chunk at offset " + std::to_string(records.front().offset)));
  if (GetParam() == Compression::kNone) {
    EXPECT_TRUE(any_problem_contains(reader->problems(), "CRC mismatch"));
  }
  std::vector<ReadMessage> want(expected.begin(), expected.begin() + 80);
  want.insert(want.end(), expected.begin() + 120, expected.end());
  EXPECT_EQ(got, want);
}

TEST_P(McapDamageTest, damaged_summary_falls_back_to_a_linear_scan) {
  // GIVEN a file whose summary has one byte flipped (in the statistics' message count)
  const std::string path = dir_.file("summary.mcap");
  std::vector<ReadMessage> expected;
  test::write_sample(path, options(), 200, 50, &expected);
  Bytes b = test::read_bytes(path);
  const std::size_t footer = b.size() - 8 - 29;
  const std::size_t summary_start = test::le(b, footer + 9, 8);
  b[summary_start + 9] ^= 0x01;
  test::write_bytes(path, b);
  // WHEN it is opened
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  // THEN the CRC mismatch is listed and every message is still found by scanning
  EXPECT_FALSE(reader->info().has_summary);
  EXPECT_TRUE(any_problem_contains(reader->problems(), "summary CRC mismatch"));
  EXPECT_EQ(reader->info().message_count, 200U);
  EXPECT_EQ(reader->info().chunk_count, 4U);
  EXPECT_EQ(test::read_all(reader.value()), expected);
}

TEST_P(McapDamageTest, recover_of_a_truncated_file_writes_a_valid_file_of_the_readable_messages) {
  // GIVEN a file cut inside the header of its seventh chunk record
  const std::string path = dir_.file("src.mcap");
  const auto chunk_ends = test::write_sample(path, options(), 400, 40, nullptr);
  const Bytes whole = test::read_bytes(path);
  const std::string cut = dir_.file("cut.mcap");
  const std::size_t cut_at = chunk_ends[5] + 30;
  test::write_bytes(cut, whole, cut_at);
  auto damaged = Reader::open(cut);
  ASSERT_TRUE(damaged.ok());
  const auto readable = test::read_all(damaged.value());
  ASSERT_EQ(readable.size(), 240U);

  // WHEN it is recovered
  const std::string out = dir_.file("out.mcap");
  auto report = recover(cut, out, options());
  ASSERT_TRUE(report.ok()) << report.status().message();

  // THEN the report counts what was kept and lost, and the output is a valid indexed file with
  // exactly the readable messages, schemas and channels
  EXPECT_EQ(report->messages_recovered, 240U);
  EXPECT_EQ(report->chunks_recovered, 6U);
  EXPECT_EQ(report->chunks_lost, 1U);
  EXPECT_FALSE(report->problems.empty());
  auto fixed = Reader::open(out);
  ASSERT_TRUE(fixed.ok());
  EXPECT_TRUE(fixed->info().has_summary);
  EXPECT_TRUE(fixed->problems().empty()) << fixed->problems().front();
  EXPECT_EQ(fixed->info().message_count, 240U);
  ASSERT_EQ(fixed->info().channels.size(), 3U);
  EXPECT_EQ(fixed->info().channels[0].metadata.at("qos"), "reliability: true");
  EXPECT_EQ(test::read_all(fixed.value()), readable);
}

TEST_P(McapDamageTest, random_byte_flips_never_deliver_a_wrong_message) {
  // GIVEN a valid file of 300 messages in 10 chunks
  const std::string path = dir_.file("src.mcap");
  std::vector<ReadMessage> expected;
  test::write_sample(path, options(), 300, 30, &expected);
  const Bytes whole = test::read_bytes(path);
  const std::string flipped = dir_.file("flipped.mcap");
  std::mt19937 rng(1234);
  for (int seed = 0; seed < 300; ++seed) {
    // WHEN one random byte (after the magic) is changed
    Bytes b = whole;
    const std::size_t at = 8 + rng() % (b.size() - 8);
    b[at] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    test::write_bytes(flipped, b);
    auto reader = Reader::open(flipped);
    ASSERT_TRUE(reader.ok()) << "byte " << at;
    const auto got = test::read_all(reader.value());
    // THEN whatever is delivered is exactly as written: the CRCs keep damage out
    for (const ReadMessage& m : got) {
      ASSERT_LT(m.sequence, expected.size()) << "byte " << at;
      ASSERT_EQ(m, expected[m.sequence]) << "byte " << at;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapDamageTest,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const ::testing::TestParamInfo<Compression>& p) {
                           const std::string n = compression_name(p.param);
                           return n.empty() ? std::string("none") : n;
                         });

class McapBadInputTest : public ::testing::Test {
 protected:
  test::TempDir dir_;
};

TEST_F(McapBadInputTest, refuses_a_file_that_is_not_mcap_with_a_clear_error) {
  // GIVEN a text file, an empty file and a missing file
  const std::string text = dir_.file("notes.txt");
  const std::string text_content = "this is not a recording, just some text\n";
  test::write_bytes(text, Bytes(text_content.begin(), text_content.end()));
  const std::string empty = dir_.file("empty.mcap");
  test::write_bytes(empty, Bytes{});
  // WHEN they are opened
  auto a = Reader::open(text);
  auto b = Reader::open(empty);
  auto c = Reader::open(dir_.file("missing.mcap"));
  // THEN the first two are kInvalidArgument "not an MCAP file", the missing one kIoError
  EXPECT_EQ(a.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(a.status().message().find("not an MCAP file"), std::string::npos);
  EXPECT_EQ(b.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(c.status().code(), core::StatusCode::kIoError);
  EXPECT_NE(c.status().message().find("missing.mcap"), std::string::npos);
}

TEST_F(McapBadInputTest, garbage_after_the_magic_is_reported_without_a_crash) {
  // GIVEN the magic followed by random bytes (many seeds), or by a zero opcode
  const Bytes magic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  std::mt19937 rng(42);
  const std::string path = dir_.file("garbage.mcap");
  for (int seed = 0; seed < 200; ++seed) {
    Bytes b = magic;
    const std::size_t n = 1 + rng() % 2000;
    for (std::size_t i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(rng()));
    test::write_bytes(path, b);
    // WHEN it is opened and read
    auto reader = Reader::open(path);
    // THEN it opens, lists at least one problem, and yields no messages
    ASSERT_TRUE(reader.ok()) << "seed " << seed;
    EXPECT_FALSE(reader->problems().empty()) << "seed " << seed;
    EXPECT_TRUE(test::read_all(reader.value()).empty()) << "seed " << seed;
  }
  Bytes zero = magic;
  zero.insert(zero.end(), 20, 0);
  test::write_bytes(path, zero);
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  EXPECT_TRUE(any_problem_contains(reader->problems(), "invalid opcode 0x00 at offset 8"));
}

TEST_F(McapBadInputTest, garbage_after_valid_chunks_keeps_the_chunks) {
  // GIVEN a valid file cut after its second chunk, then 500 random bytes
  const std::string path = dir_.file("src.mcap");
  std::vector<ReadMessage> expected;
  const auto chunk_ends = test::write_sample(path, WriterOptions{}, 120, 40, &expected);
  Bytes b = test::read_bytes(path);
  b.resize(chunk_ends[1]);
  std::mt19937 rng(7);
  for (int i = 0; i < 500; ++i) b.push_back(static_cast<std::uint8_t>(rng()));
  test::write_bytes(path, b);
  // WHEN it is read
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  // THEN the first 80 messages are read and the garbage is listed
  EXPECT_EQ(test::read_all(reader.value()),
            std::vector<ReadMessage>(expected.begin(), expected.begin() + 80));
  EXPECT_FALSE(reader->problems().empty());
}

TEST_F(McapBadInputTest, recover_refuses_to_overwrite_its_input) {
  // GIVEN a valid file
  const std::string path = dir_.file("in.mcap");
  test::write_sample(path, WriterOptions{}, 10, 0, nullptr);
  const Bytes before = test::read_bytes(path);
  // WHEN it is recovered onto itself
  auto report = recover(path, path, WriterOptions{});
  // THEN that is refused and the file is untouched
  EXPECT_EQ(report.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(test::read_bytes(path), before);
}

}  // namespace
}  // namespace mwd::mcap
