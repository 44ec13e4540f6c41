// mwd-record against the real rig: mwd-acquisition, mwd-solver and mwd-gateway on a private DDS
// domain, the recording read back with mwd::mcap::Reader; a recorder killed with SIGKILL, and
// mwd-mcap recover on what it left.
#include <filesystem>
#include <map>

#include "mwd/transport/fastdds_topics.hpp"
#include "recording_fixture.hpp"

namespace mwd::test {
namespace {

class RecordTest : public RecordingTest {};

TEST_F(RecordTest, records_a_rig_run_with_types_qos_counts_and_times) {
  // GIVEN the rig (gateway, solver) and a recorder of every rig topic
  write_file("scenario.yaml", recording_scenario(20.0));
  const std::string run_name = "run";
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway = start(run_name + "-gateway", "mwd-gateway",
                        {"--device", line.device(), "--tool-id", "tool-1", "--log-store",
                         path(run_name + ".sqlite")});
  auto& solver =
      start(run_name + "-solver", "mwd-solver", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  ChildProcess* recorder =
      &start(run_name + "-record", "mwd-record", {"--output", path(run_name + ".mcap")});
  // WHEN the acquisition, once both of its readers (solver and recorder) matched, publishes 60
  // samples and the rig has solved them
  auto& acquisition = start(run_name + "-acquisition", "mwd-acquisition",
                            {"--scenario", path("scenario.yaml"), "--count", "60",
                             "--wait-for-readers-s", "20", "--min-readers", "2"});
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  eventually([&] { return log_count(run_name + ".sqlite") >= 60; }, 10s, 200ms);
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(recorder->stop(), 0) << recorder->err();
  EXPECT_EQ(gateway.stop(), 0);
  EXPECT_EQ(solver.stop(), 0);
  EXPECT_EQ(log_count(run_name + ".sqlite"), 60u);

  // THEN the file is indexed, undamaged, and describes every rig topic with its type's IDL
  auto reader = mcap::Reader::open(path(run_name + ".mcap"));
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  const mcap::FileInfo& info = reader->info();
  EXPECT_TRUE(info.has_summary);
  EXPECT_TRUE(info.problems.empty());
  EXPECT_EQ(info.library, std::string("mwd-record ") + MWD_VERSION);
  ASSERT_EQ(info.channels.size(), transport::fastdds_topics().size());
  std::map<std::string, const mcap::Channel*> channels;
  for (const auto& c : info.channels) channels[c.topic] = &c;
  for (const auto& rig : transport::fastdds_topics()) {
    ASSERT_EQ(channels.count(rig.topic), 1u) << rig.topic;
    const mcap::Channel& c = *channels[rig.topic];
    EXPECT_EQ(c.message_encoding, "cdr");
    const mcap::Schema* schema = nullptr;
    for (const auto& s : info.schemas) {
      if (s.id == c.schema_id) schema = &s;
    }
    ASSERT_NE(schema, nullptr) << rig.topic;
    EXPECT_EQ(schema->name, rig.type_name);
    EXPECT_EQ(schema->encoding, "omgidl");
    EXPECT_EQ(schema->data, rig.idl);
    EXPECT_EQ(c.metadata.at("ros2-types"), "false");
    EXPECT_EQ(c.metadata.at("partitions"), "");
  }
  // The rig's QoS: raw samples volatile, calibration and attitude kept (transient local)
  EXPECT_EQ(channels["mwd/raw_sample"]->metadata.at("qos"),
            "durability: false\nkeyed: true\nownership: false\nreliability: true\n");
  EXPECT_EQ(channels["mwd/mag_calibration"]->metadata.at("qos"),
            "durability: true\nkeyed: true\nownership: false\nreliability: true\n");

  // AND N messages of each of raw sample and attitude, per-channel sequences 0..N-1,
  // CDR payloads as received, publish (source) time never after log (reception) time
  const auto messages = file_messages(path(run_name + ".mcap"));
  EXPECT_EQ(count_topic(messages, "mwd/raw_sample"), 60u);
  EXPECT_EQ(count_topic(messages, "mwd/attitude"), 60u);
  EXPECT_GE(count_topic(messages, "mwd/service_health"), 1u);
  std::map<std::string, std::uint32_t> next_sequence;
  std::uint64_t last_log = 0;
  for (const FileMessage& m : messages) {
    EXPECT_EQ(m.sequence, next_sequence[m.topic]++) << m.topic;
    EXPECT_LE(m.publish_time_ns, m.log_time_ns) << m.topic << " " << m.sequence;
    EXPECT_GT(m.publish_time_ns, 0u);
    EXPECT_GE(m.log_time_ns, last_log);
    last_log = m.log_time_ns;
    ASSERT_GE(m.data.size(), 4u);
    EXPECT_EQ(m.data[0], 0u);  // encapsulation CDR_LE: 00 01
    EXPECT_EQ(m.data[1], 1u);
  }
  EXPECT_NE(recorder->err().find("dropped 0, lost 0, rejected 0"), std::string::npos)
      << recorder->err();
}

TEST_F(RecordTest, a_recorder_killed_with_sigkill_leaves_its_complete_chunks_and_recover_fixes_it) {
  // GIVEN a recorder writing a run of 60 samples at 20 Hz
  write_file("scenario.yaml", recording_scenario(20.0));
  auto& recorder =
      start("record", "mwd-record", {"--output", path("killed.mcap"), "--topic", "mwd/raw_sample"});
  std::this_thread::sleep_for(1500ms);
  auto& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--scenario", path("scenario.yaml"), "--count", "60", "--wait-for-readers-s", "10"});
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  // WHEN it is killed without warning, more than a flush interval (1 s) after the last sample
  std::this_thread::sleep_for(2500ms);
  recorder.send(SIGKILL);
  ASSERT_EQ(recorder.wait_for_exit(10s), 128 + SIGKILL);

  // THEN the file has no summary, says so, and every sample is in its complete chunks
  auto reader = mcap::Reader::open(path("killed.mcap"));
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  EXPECT_FALSE(reader->info().has_summary);
  EXPECT_FALSE(reader->info().problems.empty());
  const auto messages = file_messages(path("killed.mcap"));
  ASSERT_EQ(count_topic(messages, "mwd/raw_sample"), 60u);
  for (std::uint32_t i = 0; i < 60; ++i) EXPECT_EQ(messages[i].sequence, i);

  // AND mwd-mcap recover rewrites it into a valid, indexed file with the same messages
  ASSERT_EQ(run("recover", "mwd-mcap", {"recover", path("killed.mcap"), path("recovered.mcap")}), 0)
      << ChildProcess::read_file(path("recover.err"));
  auto recovered = mcap::Reader::open(path("recovered.mcap"));
  ASSERT_TRUE(recovered.ok());
  EXPECT_TRUE(recovered->info().has_summary);
  EXPECT_TRUE(recovered->info().problems.empty());
  const auto again = file_messages(path("recovered.mcap"));
  ASSERT_EQ(again.size(), messages.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].data, messages[i].data) << i;
    EXPECT_EQ(again[i].log_time_ns, messages[i].log_time_ns) << i;
    EXPECT_EQ(again[i].sequence, messages[i].sequence) << i;
  }
  ASSERT_EQ(recovered->info().channels.size(), 1u);
  EXPECT_EQ(recovered->info().channels[0].metadata.at("qos"),
            "durability: false\nkeyed: true\nownership: false\nreliability: true\n");
}

TEST_F(RecordTest, splits_a_recording_by_duration_into_numbered_files) {
  // GIVEN a recorder that starts a new file every second of log time
  // WHEN it records 40 samples at 20 Hz (2 s)
  write_file("scenario.yaml", recording_scenario(20.0));
  auto& recorder = start("record", "mwd-record",
                         {"--output", path("split.mcap"), "--topic", "mwd/raw_sample",
                          "--split-duration-s", "1", "--compression", "lz4"});
  std::this_thread::sleep_for(1500ms);
  auto& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--scenario", path("scenario.yaml"), "--count", "40", "--wait-for-readers-s", "10"});
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(recorder.stop(), 0) << recorder.err();
  // THEN split-000.mcap, split-001.mcap, ... together hold the 40 samples, sequences on
  std::vector<std::uint32_t> sequences;
  int files = 0;
  for (int i = 0; i < 10; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "split-%03d.mcap", i);
    if (!std::filesystem::exists(path(name))) break;
    ++files;
    auto reader = mcap::Reader::open(path(name));
    ASSERT_TRUE(reader.ok());
    EXPECT_TRUE(reader->info().has_summary) << name;
    if (reader->info().message_count > 0) {
      EXPECT_EQ(reader->info().compression_chunks.count("lz4"), 1u) << name;
    }
    for (const auto& m : file_messages(path(name))) sequences.push_back(m.sequence);
  }
  EXPECT_GE(files, 2);
  ASSERT_EQ(sequences.size(), 40u);
  for (std::uint32_t i = 0; i < 40; ++i) EXPECT_EQ(sequences[i], i);
}

TEST_F(RecordTest, stops_with_a_clear_error_on_a_bad_config_or_an_unknown_topic) {
  // GIVEN a config with a misspelt key, and a topic that is not the rig's
  write_file("bad.yaml", "record:\n  outptu: x.mcap\n");
  // WHEN mwd-record starts with either
  auto bad_config = run("bad-config", "mwd-record", {"--config", path("bad.yaml")});
  auto bad_topic = run("bad-topic", "mwd-record", {"--topic", "mwd/nothing"});
  // THEN it exits with status 2 naming the mistake
  EXPECT_EQ(bad_config, 2);
  EXPECT_NE(ChildProcess::read_file(path("bad-config.err")).find("outptu"), std::string::npos);
  EXPECT_EQ(bad_topic, 2);
  EXPECT_NE(ChildProcess::read_file(path("bad-topic.err")).find("mwd/nothing"), std::string::npos);
}

}  // namespace
}  // namespace mwd::test
