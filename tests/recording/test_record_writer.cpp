// The file side of mwd-record without DDS: what RecordWriter and RecordQueue put in MCAP files,
// read back with mwd::mcap::Reader from real files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/recorder/channel_qos.hpp"
#include "mwd/recorder/record_queue.hpp"
#include "mwd/recorder/record_writer.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd::recorder {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

std::vector<RecordTopic> two_topics() {
  RecordTopic raw{
      "mwd/raw_sample", "mwd::idl::RawSample", "module mwd { struct RawSample {}; };", {}};
  RecordTopic attitude{
      "mwd/attitude", "mwd::idl::Attitude", "module mwd { struct Attitude {}; };", {}};
  attitude.qos.transient_local = true;
  return {raw, attitude};
}

ReceivedSample sample(std::size_t topic, std::uint8_t tag, std::int64_t reception_ns,
                      std::size_t size = 12) {
  ReceivedSample s;
  s.topic_index = topic;
  s.data.assign(size, tag);
  s.data[0] = 0;  // a CDR_LE encapsulation header, as received
  s.data[1] = 1;
  s.data[2] = 0;
  s.data[3] = 0;
  s.reception_timestamp_ns = reception_ns;
  s.source_timestamp_ns = reception_ns - 1000;
  return s;
}

struct Read {
  const mcap::Channel* channel;
  mcap::MessageView view;
  std::vector<std::uint8_t> data;
};

std::vector<Read> read_all(mcap::Reader& reader) {
  std::vector<Read> out;
  const auto& channels = reader.info().channels;
  EXPECT_TRUE(reader
                  .read_messages(
                      {},
                      [&](const mcap::MessageView& m, const mcap::Channel& c, const mcap::Schema*) {
                        const mcap::Channel* stable = nullptr;
                        for (const auto& known : channels) {
                          if (known.id == c.id) stable = &known;
                        }
                        out.push_back({stable, m, {m.data, m.data + m.size}});
                        return true;
                      })
                  .ok());
  return out;
}

class RecordWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.emplace("mwd-record-writer-" +
                 std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  }
  void TearDown() override {
    if (HasFailure()) dir_->keep();
    dir_.reset();
  }
  std::string path(const std::string& name) const { return dir_->file(name); }

  RecordWriterOptions options(const std::string& name) const {
    RecordWriterOptions o;
    o.path = path(name);
    o.library = "mwd-record test";
    return o;
  }

  std::optional<mwd::test::TempDir> dir_;
};

TEST_F(RecordWriterTest, writes_schemas_channels_and_messages_as_dds_record_and_replay_does) {
  // GIVEN a writer for two topics
  auto writer = RecordWriter::open(options("a.mcap"), two_topics(), 0);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  // WHEN three raw samples and two attitudes are written and the file closed
  for (std::uint8_t i = 0; i < 3; ++i) {
    ASSERT_TRUE((*writer)->write(sample(0, 10 + i, (i + 1) * kSecond)).ok());
  }
  for (std::uint8_t i = 0; i < 2; ++i) {
    ASSERT_TRUE((*writer)->write(sample(1, 20 + i, (i + 1) * kSecond + 500)).ok());
  }
  ASSERT_TRUE((*writer)->close().ok());
  EXPECT_EQ((*writer)->written(0), 3u);
  EXPECT_EQ((*writer)->written(1), 2u);

  // THEN the file has a schema per type with the IDL text, a channel per topic with its QoS
  auto reader = mcap::Reader::open(path("a.mcap"));
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  const mcap::FileInfo& info = reader->info();
  EXPECT_TRUE(info.has_summary);
  EXPECT_TRUE(info.problems.empty());
  EXPECT_EQ(info.library, "mwd-record test");
  ASSERT_EQ(info.schemas.size(), 2u);
  EXPECT_EQ(info.schemas[0].name, "mwd::idl::RawSample");
  EXPECT_EQ(info.schemas[0].encoding, "omgidl");
  EXPECT_EQ(info.schemas[0].data, "module mwd { struct RawSample {}; };");
  ASSERT_EQ(info.channels.size(), 2u);
  const mcap::Channel& raw = info.channels[0];
  EXPECT_EQ(raw.topic, "mwd/raw_sample");
  EXPECT_EQ(raw.message_encoding, "cdr");
  EXPECT_EQ(raw.schema_id, info.schemas[0].id);
  EXPECT_EQ(raw.metadata.at("qos"),
            "durability: false\nkeyed: true\nownership: false\nreliability: true\n");
  EXPECT_EQ(raw.metadata.at("partitions"), "");
  EXPECT_EQ(raw.metadata.at("ros2-types"), "false");
  EXPECT_EQ(info.channels[1].metadata.at("qos"),
            "durability: true\nkeyed: true\nownership: false\nreliability: true\n");
  EXPECT_EQ(info.message_count, 5u);

  // AND every message carries its payload, reception as log time, source as publish time and a
  // per-channel sequence
  auto messages = read_all(reader.value());
  ASSERT_EQ(messages.size(), 5u);
  std::map<std::string, std::vector<std::uint32_t>> sequences;
  for (const Read& m : messages) {
    ASSERT_NE(m.channel, nullptr);
    sequences[m.channel->topic].push_back(m.view.sequence);
    EXPECT_EQ(m.view.publish_time_ns + 1000, m.view.log_time_ns);
    ASSERT_EQ(m.data.size(), 12u);
    EXPECT_EQ(m.data[1], 1u);
  }
  EXPECT_EQ(sequences["mwd/raw_sample"], (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(sequences["mwd/attitude"], (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(messages[0].data[5], 10u);
  EXPECT_EQ(messages[0].view.log_time_ns, static_cast<std::uint64_t>(kSecond));
}

TEST_F(RecordWriterTest, a_file_never_closed_keeps_every_message_flushed_by_tick) {
  // GIVEN a writer with a one-second flush interval
  auto writer = RecordWriter::open(options("open.mcap"), two_topics(), 0);
  ASSERT_TRUE(writer.ok());
  for (std::uint8_t i = 0; i < 5; ++i) ASSERT_TRUE((*writer)->write(sample(0, i, i + 1)).ok());
  // WHEN tick runs before the interval, then after it
  ASSERT_TRUE((*writer)->tick(kSecond / 2).ok());
  auto early = mcap::Reader::open(path("open.mcap"));
  ASSERT_TRUE(early.ok());
  const std::size_t before_interval = read_all(early.value()).size();
  ASSERT_TRUE((*writer)->tick(kSecond + 1).ok());
  ASSERT_TRUE((*writer)->write(sample(0, 9, 10)).ok());  // in a chunk not yet on disk

  // THEN the file as it is on disk (as a killed recorder leaves it) has the five flushed
  // messages, found by a scan, and says it has no summary
  auto reader = mcap::Reader::open(path("open.mcap"));
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  EXPECT_FALSE(reader->info().has_summary);
  EXPECT_FALSE(reader->info().problems.empty());
  EXPECT_EQ(before_interval, 0u);
  const auto messages = read_all(reader.value());
  ASSERT_EQ(messages.size(), 5u);
  EXPECT_EQ(messages[4].view.sequence, 4u);
  EXPECT_EQ(reader->info().channels.size(), 2u);
}

TEST_F(RecordWriterTest, splits_by_size_into_numbered_files_that_each_describe_every_channel) {
  // GIVEN 1 kB chunks and files split at 3 kB
  RecordWriterOptions o = options("rig.mcap");
  o.compression = mcap::Compression::kNone;
  o.chunk_size = 1000;
  o.split_size_bytes = 3000;
  auto writer = RecordWriter::open(o, two_topics(), 0);
  ASSERT_TRUE(writer.ok());
  // WHEN 60 samples of 200 bytes are written
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE((*writer)->write(sample(static_cast<std::size_t>(i % 2), 1, i + 1, 200)).ok());
  }
  ASSERT_TRUE((*writer)->close().ok());

  // THEN there are several files rig-000.mcap, rig-001.mcap, ..., each complete and
  // describing both channels, with sequences running on from one file to the next
  const auto& files = (*writer)->files();
  ASSERT_GE(files.size(), 3u);
  EXPECT_EQ(files[0], path("rig-000.mcap"));
  EXPECT_EQ(files[1], path("rig-001.mcap"));
  EXPECT_FALSE(std::filesystem::exists(path("rig.mcap")));
  std::uint64_t total = 0;
  std::vector<std::uint32_t> raw_sequences;
  for (const std::string& file : files) {
    auto reader = mcap::Reader::open(file);
    ASSERT_TRUE(reader.ok()) << file;
    EXPECT_TRUE(reader->info().has_summary) << file;
    EXPECT_TRUE(reader->info().problems.empty()) << file;
    EXPECT_EQ(reader->info().channels.size(), 2u) << file;
    EXPECT_EQ(reader->info().schemas.size(), 2u) << file;
    for (const Read& m : read_all(reader.value())) {
      ++total;
      if (m.channel->topic == "mwd/raw_sample") raw_sequences.push_back(m.view.sequence);
    }
  }
  EXPECT_EQ(total, 60u);
  ASSERT_EQ(raw_sequences.size(), 30u);
  for (std::uint32_t i = 0; i < 30; ++i) EXPECT_EQ(raw_sequences[i], i);
}

TEST_F(RecordWriterTest, splits_by_log_time_duration) {
  // GIVEN files of one second of log time each
  RecordWriterOptions o = options("d.mcap");
  o.split_duration_ns = kSecond;
  auto writer = RecordWriter::open(o, two_topics(), 0);
  ASSERT_TRUE(writer.ok());
  // WHEN samples arrive at 0, 0.5, 1.0, 1.5 and 2.5 s
  for (std::int64_t t : {0LL, 500LL, 1000LL, 1500LL, 2500LL}) {
    ASSERT_TRUE((*writer)->write(sample(0, 1, 10 * kSecond + t * 1'000'000)).ok());
  }
  ASSERT_TRUE((*writer)->close().ok());
  // THEN three files hold 2, 2 and 1 messages
  ASSERT_EQ((*writer)->files().size(), 3u);
  std::vector<std::uint64_t> counts;
  for (const auto& file : (*writer)->files()) {
    auto reader = mcap::Reader::open(file);
    ASSERT_TRUE(reader.ok());
    counts.push_back(reader->info().message_count);
  }
  EXPECT_EQ(counts, (std::vector<std::uint64_t>{2, 2, 1}));
}

TEST_F(RecordWriterTest, a_topics_log_time_never_runs_backwards_so_a_replay_keeps_the_order_taken) {
  // GIVEN a writer for two topics
  auto writer = RecordWriter::open(options("order.mcap"), two_topics(), 0);
  ASSERT_TRUE(writer.ok());
  // WHEN the first attitude taken carries a later reception time than the next two (it had
  // none and was stamped when taken), and a raw sample arrives earlier than both
  ASSERT_TRUE((*writer)->write(sample(1, 30, 5 * kSecond)).ok());
  ASSERT_TRUE((*writer)->write(sample(1, 31, 4 * kSecond)).ok());
  ASSERT_TRUE((*writer)->write(sample(1, 32, 6 * kSecond)).ok());
  ASSERT_TRUE((*writer)->write(sample(0, 10, 3 * kSecond)).ok());
  ASSERT_TRUE((*writer)->close().ok());
  auto reader = mcap::Reader::open(path("order.mcap"));
  ASSERT_TRUE(reader.ok());
  // THEN in log-time order the attitudes come as taken (the second raised to the first's log
  // time), and the other topic keeps its own, earlier, reception time
  auto messages = read_all(reader.value());
  ASSERT_EQ(messages.size(), 4u);
  EXPECT_EQ(messages[0].channel->topic, "mwd/raw_sample");
  EXPECT_EQ(messages[0].view.log_time_ns, static_cast<std::uint64_t>(3 * kSecond));
  std::vector<std::uint32_t> sequences;
  std::vector<std::uint64_t> log_times;
  std::vector<std::uint8_t> tags;
  for (std::size_t i = 1; i < messages.size(); ++i) {
    EXPECT_EQ(messages[i].channel->topic, "mwd/attitude");
    sequences.push_back(messages[i].view.sequence);
    log_times.push_back(messages[i].view.log_time_ns);
    tags.push_back(messages[i].data[5]);
  }
  EXPECT_EQ(sequences, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(tags, (std::vector<std::uint8_t>{30, 31, 32}));
  EXPECT_EQ(log_times, (std::vector<std::uint64_t>{5 * kSecond, 5 * kSecond, 6 * kSecond}));
}

TEST_F(RecordWriterTest, rejects_a_sample_of_a_topic_it_does_not_record) {
  auto writer = RecordWriter::open(options("x.mcap"), two_topics(), 0);
  ASSERT_TRUE(writer.ok());
  const core::Status status = (*writer)->write(sample(2, 1, 1));
  EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ((*writer)->written_total(), 0u);
}

TEST_F(RecordWriterTest, refuses_an_output_it_cannot_create) {
  RecordWriterOptions o = options("no-such-dir/x.mcap");
  auto writer = RecordWriter::open(o, two_topics(), 0);
  ASSERT_FALSE(writer.ok());
  EXPECT_EQ(writer.status().code(), core::StatusCode::kIoError);
}

TEST_F(RecordWriterTest, names_split_files_with_three_digit_numbers) {
  EXPECT_EQ(split_file_name("dir/rig.mcap", 2), "dir/rig-002.mcap");
  EXPECT_EQ(split_file_name("rig.mcap", 0), "rig-000.mcap");
  EXPECT_EQ(split_file_name("rig", 12), "rig-012");
}

class RecordQueueTest : public RecordWriterTest {};

TEST_F(RecordQueueTest, writes_every_sample_handed_in_from_several_threads) {
  // GIVEN a queue in front of a writer
  auto writer = RecordWriter::open(options("q.mcap"), two_topics(), 0);
  ASSERT_TRUE(writer.ok());
  auto logger = std::make_shared<spdlog::logger>("test");
  RecordQueue queue(std::move(writer).value(), logger);
  // WHEN four threads hand in 500 samples each, then the queue finishes
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&queue, t] {
      for (int i = 0; i < 500; ++i) {
        queue.on_sample(sample(static_cast<std::size_t>(t % 2), 1, t * 1000 + i + 1));
      }
    });
  }
  for (auto& thread : threads) thread.join();
  ASSERT_TRUE(queue.finish().ok());
  // THEN all 2000 are in the file, each channel's sequences 0..999 once
  EXPECT_EQ(queue.dropped(), 0u);
  EXPECT_EQ(queue.queued_total(), 2000u);
  EXPECT_EQ(queue.writer().written_total(), 2000u);
  auto reader = mcap::Reader::open(path("q.mcap"));
  ASSERT_TRUE(reader.ok());
  std::map<std::string, std::set<std::uint32_t>> sequences;
  for (const Read& m : read_all(reader.value()))
    sequences[m.channel->topic].insert(m.view.sequence);
  ASSERT_EQ(sequences["mwd/raw_sample"].size(), 1000u);
  EXPECT_EQ(*sequences["mwd/raw_sample"].rbegin(), 999u);
  EXPECT_EQ(sequences["mwd/attitude"].size(), 1000u);
  // AND a sample after the end is counted as dropped, not lost in silence
  queue.on_sample(sample(0, 1, 5));
  EXPECT_EQ(queue.dropped(), 1u);
}

TEST(ChannelQosTest, round_trips_the_qos_metadata) {
  ChannelQos qos;
  qos.reliable = false;
  qos.transient_local = true;
  qos.exclusive_ownership = true;
  qos.partitions = "w1:p;";
  auto parsed = parse_channel_qos(channel_metadata(qos));
  ASSERT_TRUE(parsed.ok());
  EXPECT_FALSE(parsed->reliable);
  EXPECT_TRUE(parsed->transient_local);
  EXPECT_TRUE(parsed->exclusive_ownership);
  EXPECT_TRUE(parsed->keyed);
  EXPECT_EQ(parsed->partitions, "w1:p;");
}

TEST(ChannelQosTest, rejects_qos_metadata_that_is_not_a_map_of_booleans) {
  EXPECT_EQ(parse_channel_qos({{"qos", "reliability: maybe"}}).status().code(),
            core::StatusCode::kInvalidArgument);
  EXPECT_EQ(parse_channel_qos({{"qos", "- a\n- b"}}).status().code(),
            core::StatusCode::kParseError);
  // A file from another tool with no qos entry: the defaults
  auto none = parse_channel_qos({});
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->reliable);
}

}  // namespace
}  // namespace mwd::recorder
