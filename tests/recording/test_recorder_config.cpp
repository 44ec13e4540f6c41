// The `record:` and `replay:` sections of the YAML configs: values read, mistakes named.
#include <gtest/gtest.h>

#include "mwd/recorder/recorder_config.hpp"

namespace mwd::recorder {
namespace {

YAML::Node yaml(const char* text) {
  return YAML::Load(text);
}

class RecorderConfigTest : public ::testing::Test {};

TEST_F(RecorderConfigTest, reads_the_record_section) {
  RecordConfig config;
  const core::Status status = read_record_config(yaml(R"(
log_level: debug
bus: {domain_id: 3}
record:
  output: rig.mcap
  topics: [mwd/raw_sample, mwd/attitude]
  compression: lz4
  chunk_size: 4096
  split_size_mb: 100
  split_duration_s: 600
  duration_s: 30
  flush_interval_s: 0.5
)"),
                                                 config, "record.yaml");
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(config.log_level, "debug");
  EXPECT_EQ(config.output, "rig.mcap");
  EXPECT_EQ(config.topics, (std::vector<std::string>{"mwd/raw_sample", "mwd/attitude"}));
  EXPECT_EQ(config.compression, "lz4");
  EXPECT_EQ(config.chunk_size, 4096u);
  EXPECT_DOUBLE_EQ(config.split_size_mb, 100.0);
  EXPECT_DOUBLE_EQ(config.split_duration_s, 600.0);
  EXPECT_DOUBLE_EQ(config.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(config.flush_interval_s, 0.5);
}

TEST_F(RecorderConfigTest, rejects_unknown_keys_and_bad_values_naming_them) {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"record: {outptu: x.mcap}", "outptu"},
      {"recrod: {}", "recrod"},
      {"record: {compression: brotli}", "compression"},
      {"record: {topics: [mwd/nothing]}", "mwd/nothing"},
      {"record: {duration_s: -1}", "duration_s"},
      {"record: {chunk_size: many}", "chunk_size"},
      {"record: {flush_interval_s: 0}", "flush_interval_s"},
  };
  for (const auto& c : cases) {
    RecordConfig config;
    const core::Status status = read_record_config(yaml(c.text), config, "r.yaml");
    EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument) << c.text;
    EXPECT_NE(status.message().find(c.expected), std::string::npos) << status.message();
    EXPECT_EQ(config.compression, "zstd") << "a bad file leaves the defaults";
  }
}

TEST_F(RecorderConfigTest, reads_the_replay_section_and_rejects_a_negative_rate) {
  ReplayConfig config;
  ASSERT_TRUE(read_replay_config(yaml(R"(
replay: {topics: [mwd/raw_sample], rate: 2, start_offset_s: 1.5, duration_s: 3, loop: true,
         wait_for_readers_s: 4, ack_timeout_s: 2, progress: true}
)"),
                                 config, "p.yaml")
                  .ok());
  EXPECT_DOUBLE_EQ(config.rate, 2.0);
  EXPECT_DOUBLE_EQ(config.start_offset_s, 1.5);
  EXPECT_DOUBLE_EQ(config.duration_s, 3.0);
  EXPECT_TRUE(config.loop);
  EXPECT_TRUE(config.progress);
  ReplayConfig bad;
  const core::Status status = read_replay_config(yaml("replay: {rate: -1}"), bad, "p.yaml");
  EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("rate"), std::string::npos);
  EXPECT_EQ(read_replay_config(yaml("replay: {speed: 2}"), bad, "p.yaml").code(),
            core::StatusCode::kInvalidArgument);
}

TEST_F(RecorderConfigTest, default_output_is_named_after_the_utc_time) {
  // 2026-01-02T03:04:05Z
  EXPECT_EQ(default_output_name(1767323045LL * 1'000'000'000LL), "rig-20260102T030405Z.mcap");
}

}  // namespace
}  // namespace mwd::recorder
