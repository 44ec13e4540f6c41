// Writer -> Reader round trips for every compression: messages, schemas, channels, the summary's
// counts, log-time order across chunks, filters, large messages and empty files.
#include <gtest/gtest.h>

#include "mcap_test_util.hpp"

namespace mwd::mcap {
namespace {

using test::Bytes;
using test::ReadMessage;

class McapRoundTripTest : public ::testing::TestWithParam<Compression> {
 protected:
  WriterOptions options(std::uint64_t chunk_size = 4096) const {
    WriterOptions o;
    o.compression = GetParam();
    o.chunk_size = chunk_size;
    o.profile = "";
    return o;
  }
  test::TempDir dir_;
};

TEST_P(McapRoundTripTest, reads_back_every_message_schema_and_channel) {
  // GIVEN 3000 messages on three channels, written in chunks of 4 KiB
  const std::string path = dir_.file("round.mcap");
  std::vector<ReadMessage> expected;
  test::write_sample(path, options(), 3000, 0, &expected);

  // WHEN the file is opened and read
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  const FileInfo& info = reader->info();

  // THEN the summary describes it and every message comes back unchanged, in order
  EXPECT_TRUE(info.has_summary);
  EXPECT_TRUE(info.problems.empty()) << info.problems.front();
  EXPECT_EQ(info.library, "mwd");
  EXPECT_EQ(info.message_count, 3000U);
  EXPECT_EQ(info.start_time_ns, 1000U);
  EXPECT_EQ(info.end_time_ns, 1000U + 10U * 2999U);
  ASSERT_EQ(info.schemas.size(), 2U);
  EXPECT_EQ(info.schemas[0].name, "mwd::idl::RawSample");
  EXPECT_EQ(info.schemas[0].encoding, "omgidl");
  EXPECT_EQ(info.schemas[0].data, "struct RawSample {};");
  ASSERT_EQ(info.channels.size(), 3U);
  EXPECT_EQ(info.channels[0].topic, "/a");
  EXPECT_EQ(info.channels[0].message_encoding, "cdr");
  EXPECT_EQ(info.channels[0].metadata.at("qos"), "reliability: true");
  EXPECT_EQ(info.channels[2].metadata.at("ros2-types"), "false");
  EXPECT_EQ(info.channels[2].schema_id, info.schemas[1].id);
  for (const Channel& ch : info.channels) EXPECT_EQ(info.channel_message_counts.at(ch.id), 1000U);
  EXPECT_GT(info.chunk_count, 10U);
  ASSERT_EQ(info.compression_chunks.size(), 1U);
  EXPECT_EQ(info.compression_chunks.begin()->first, compression_name(GetParam()));
  EXPECT_EQ(info.compression_chunks.begin()->second, info.chunk_count);

  const auto got = test::read_all(reader.value());
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << "message " << i;
  EXPECT_EQ(reader->chunks_read(), info.chunk_count);
  EXPECT_EQ(reader->chunks_skipped(), 0U);
}

TEST_P(McapRoundTripTest, orders_messages_by_log_time_across_overlapping_chunks) {
  // GIVEN chunks whose time ranges interleave (late arrivals), with equal times in two chunks
  const std::string path = dir_.file("order.mcap");
  {
    auto w = Writer::open(path, options());
    ASSERT_TRUE(w.ok());
    ASSERT_EQ(*w.value().add_schema("S", "omgidl", ""), 1);
    ASSERT_EQ(*w.value().add_channel(1, "/t", "cdr", {}), 1);
    const std::uint64_t times[][3] = {{100, 300, 500}, {200, 300, 400}, {50, 600, 300}};
    std::uint32_t seq = 0;
    for (const auto& chunk : times) {
      for (std::uint64_t t : chunk) {
        const std::uint8_t byte = static_cast<std::uint8_t>(seq);
        ASSERT_TRUE(w.value().write({1, seq++, t, t, &byte, 1}).ok());
      }
      ASSERT_TRUE(w.value().flush().ok());
    }
    ASSERT_TRUE(w.value().close().ok());
  }
  // WHEN it is read
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  EXPECT_EQ(reader->info().chunk_count, 3U);
  const auto got = test::read_all(reader.value());

  // THEN messages come by log time; equal times in file order
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
  for (const auto& m : got) order.emplace_back(m.log_time_ns, m.sequence);
  const std::vector<std::pair<std::uint64_t, std::uint32_t>> want = {
      {50, 6}, {100, 0}, {200, 3}, {300, 1}, {300, 4}, {300, 8}, {400, 5}, {500, 2}, {600, 7}};
  EXPECT_EQ(order, want);
}

TEST_P(McapRoundTripTest, filters_by_topic_and_log_time_range) {
  // GIVEN the sample file (log times 1000 + 10 i)
  const std::string path = dir_.file("filter.mcap");
  std::vector<ReadMessage> expected;
  test::write_sample(path, options(), 600, 0, &expected);
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());

  // WHEN only /b and /c in [2000, 3000) are asked for
  ReadOptions ro;
  ro.topics = {"/b", "/c"};
  ro.start_time_ns = 2000;
  ro.end_time_ns = 3000;
  const auto got = test::read_all(reader.value(), ro);

  // THEN exactly those come back
  std::vector<ReadMessage> want;
  for (const auto& m : expected) {
    if (m.topic != "/a" && m.log_time_ns >= 2000 && m.log_time_ns < 3000) want.push_back(m);
  }
  ASSERT_EQ(want.size(), 67U);  // i in [100, 200) less the 33 on /a
  EXPECT_EQ(got, want);
}

TEST_P(McapRoundTripTest, stops_when_the_visitor_returns_false) {
  // GIVEN the sample file
  const std::string path = dir_.file("stop.mcap");
  test::write_sample(path, options(), 300, 0, nullptr);
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  // WHEN the visitor stops after 7 messages
  int visits = 0;
  ASSERT_TRUE(reader.value()
                  .read_messages({}, [&](const MessageView&, const Channel&,
                                         const Schema*) { return ++visits < 7; })
                  .ok());
  // THEN no more are visited
  EXPECT_EQ(visits, 7);
}

TEST_P(McapRoundTripTest, writes_a_message_larger_than_the_chunk_size) {
  // GIVEN a 300 kB message between two small ones, with 4 KiB chunks
  const std::string path = dir_.file("large.mcap");
  const Bytes big = test::payload(7, 300000);
  const Bytes small = test::payload(1, 10);
  {
    auto w = Writer::open(path, options());
    ASSERT_TRUE(w.ok());
    ASSERT_EQ(*w.value().add_channel(0, "/big", "cdr", {}), 1);
    ASSERT_TRUE(w.value().write({1, 0, 10, 10, small.data(), small.size()}).ok());
    ASSERT_TRUE(w.value().write({1, 1, 20, 20, big.data(), big.size()}).ok());
    ASSERT_TRUE(w.value().write({1, 2, 30, 30, small.data(), small.size()}).ok());
  }  // the destructor closes
  // WHEN it is read
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  const auto got = test::read_all(reader.value());
  // THEN all three come back whole; the channel has no schema
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got[1].data, big);
  EXPECT_EQ(got[2].data, small);
  EXPECT_EQ(got[0].schema_name, "");
  EXPECT_EQ(reader->info().chunk_count, 2U);  // the big one ends the first chunk
}

TEST_P(McapRoundTripTest, empty_file_has_a_summary_and_zero_messages) {
  // GIVEN a writer opened and closed with nothing written
  const std::string path = dir_.file("empty.mcap");
  {
    auto w = Writer::open(path, options());
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(w->message_count(), 0U);
    ASSERT_TRUE(w.value().close().ok());
    ASSERT_TRUE(w.value().close().ok());  // twice: a no-op
  }
  // WHEN it is opened
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  // THEN it is valid and empty
  EXPECT_TRUE(reader->info().has_summary);
  EXPECT_TRUE(reader->problems().empty());
  EXPECT_EQ(reader->info().message_count, 0U);
  EXPECT_EQ(reader->info().chunk_count, 0U);
  EXPECT_TRUE(test::read_all(reader.value()).empty());
}

TEST_P(McapRoundTripTest, rejects_a_message_on_an_unknown_channel) {
  // GIVEN a writer with one channel
  const std::string path = dir_.file("unknown.mcap");
  auto w = Writer::open(path, options());
  ASSERT_TRUE(w.ok());
  ASSERT_EQ(*w.value().add_channel(0, "/t", "cdr", {}), 1);
  // WHEN a message names channel 2, or a channel names schema 5
  const std::uint8_t byte = 0;
  const core::Status s = w.value().write({2, 0, 1, 1, &byte, 1});
  auto ch = w.value().add_channel(5, "/u", "cdr", {});
  // THEN both are refused with kInvalidArgument and nothing is counted
  EXPECT_EQ(s.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("unknown channel 2"), std::string::npos);
  EXPECT_EQ(ch.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(w->message_count(), 0U);
}

TEST_P(McapRoundTripTest, flush_makes_complete_chunks_readable_before_close) {
  // GIVEN a writer that flushed after 50 messages and then wrote 10 more, still open
  const std::string path = dir_.file("open.mcap");
  auto w = Writer::open(path, options(1 << 20));
  ASSERT_TRUE(w.ok());
  ASSERT_EQ(*w.value().add_channel(0, "/t", "cdr", {}), 1);
  const Bytes data = test::payload(3, 100);
  for (std::uint32_t i = 0; i < 60; ++i) {
    ASSERT_TRUE(w.value().write({1, i, i, i, data.data(), data.size()}).ok());
    if (i == 49) {
      ASSERT_TRUE(w.value().flush().ok());
    }
  }
  // WHEN another reader opens the file now
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  // THEN the flushed 50 are there (found by a linear scan), the unflushed 10 are not
  EXPECT_FALSE(reader->info().has_summary);
  EXPECT_EQ(reader->info().message_count, 50U);
  EXPECT_EQ(test::read_all(reader.value()).size(), 50U);
  EXPECT_EQ(w->bytes_written(), test::read_bytes(path).size());
}

TEST_P(McapRoundTripTest, chunks_ended_by_size_reach_the_file_without_flush) {
  // GIVEN a writer with 4 KiB chunks that wrote 200 messages of 100 bytes and never flushed
  const std::string path = dir_.file("unflushed.mcap");
  auto w = Writer::open(path, options(4096));
  ASSERT_TRUE(w.ok());
  ASSERT_EQ(*w.value().add_channel(0, "/t", "cdr", {}), 1);
  const Bytes data = test::payload(5, 100);
  for (std::uint32_t i = 0; i < 200; ++i) {
    ASSERT_TRUE(w.value().write({1, i, i, i, data.data(), data.size()}).ok());
  }
  // WHEN another reader opens the file (as after the writer was killed)
  auto reader = Reader::open(path);
  ASSERT_TRUE(reader.ok());
  // THEN every ended chunk is there: 4096 / 131 bytes per record = 32 messages per chunk, 6 chunks
  EXPECT_EQ(reader->info().chunk_count, 6U);
  EXPECT_EQ(test::read_all(reader.value()).size(), 6U * 32U);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapRoundTripTest,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const ::testing::TestParamInfo<Compression>& p) {
                           const std::string n = compression_name(p.param);
                           return n.empty() ? std::string("none") : n;
                         });

TEST(McapCompressionTest, parses_names_and_rejects_unknown_ones) {
  EXPECT_EQ(*parse_compression("none"), Compression::kNone);
  EXPECT_EQ(*parse_compression("zstd"), Compression::kZstd);
  EXPECT_EQ(*parse_compression("lz4"), Compression::kLz4);
  EXPECT_EQ(parse_compression("gzip").status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_STREQ(compression_name(Compression::kNone), "");
  EXPECT_STREQ(compression_name(Compression::kZstd), "zstd");
  EXPECT_STREQ(compression_name(Compression::kLz4), "lz4");
}

}  // namespace
}  // namespace mwd::mcap
