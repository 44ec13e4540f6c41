// mwd-record writing to a small real file system (a tmpfs) until the disk is full: it reports
// the failure and exits 1 on its own, and the file it leaves opens indexed and undamaged with
// every message of the chunks it wrote, per-channel sequences 0..n-1 without a hole.
#include <atomic>
#include <filesystem>
#include <thread>

#include "mwd/test/small_fs.hpp"
#include "recording_fixture.hpp"

namespace mwd::test {
namespace {

class RecordFullDiskTest : public RecordingTest {};

TEST_F(RecordFullDiskTest, a_recorder_that_fills_its_disk_closes_a_valid_file_and_exits_1) {
  // GIVEN mwd-record of the attitude topic onto a 512 KiB tmpfs, uncompressed, 16 KiB chunks
  SmallFs fs(512 << 10);
  ASSERT_TRUE(fs.ok()) << fs.error();
  const std::string file = fs.file("rec.mcap");
  auto& recorder = start("record", "mwd-record",
                         {"--output", file, "--topic", "mwd/attitude", "--compression", "none",
                          "--chunk-size", "16384", "--flush-interval-s", "0.2"});
  transport::FastDdsBusConfig config;
  config.domain_id = domain_id_;
  config.qos_file = loopback_qos();
  config.participant_name = "record-full-disk-test";
  auto bus = transport::make_fastdds_bus(config);
  ASSERT_TRUE(bus.ok()) << bus.status().message();
  auto writer = std::move(bus.value()->writer<transport::AttitudeMsg>()).value();
  // WHEN attitudes come at 2 kHz until the recorder stops by itself
  std::atomic<bool> stop{false};
  std::uint64_t published = 0;
  std::thread publisher([&] {
    transport::AttitudeMsg a;
    a.tool_id = "tool-1";
    a.model = "exact";
    while (!stop) {
      a.sequence = published;
      a.t_sample_ns = static_cast<std::int64_t>(published) * 500'000;
      a.inclination_deg = 10.0 + static_cast<double>(published % 1000) * 1e-3;
      if (writer->write(a).ok()) ++published;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  const std::optional<int> code = recorder.wait_for_exit(60s);
  stop = true;
  publisher.join();
  // THEN it exited 1 saying the disk is full and the file is closed with its summary
  ASSERT_TRUE(code.has_value()) << "the recorder did not stop on the full disk\n" << recorder.err();
  EXPECT_EQ(*code, 1) << recorder.err();
  const std::string err = recorder.err();
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_NE(err.find("the file is closed with its summary"), std::string::npos) << err;
  // AND the file opens indexed, undamaged, and mwd-mcap reads it
  auto reader = mcap::Reader::open(file);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  EXPECT_TRUE(reader->info().has_summary);
  EXPECT_TRUE(reader->info().problems.empty());
  const auto info = run_process({bin("mwd-mcap"), "info", file});
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
  // AND it holds messages 0..n-1 of the attitude channel, n as its statistics say
  const auto messages = file_messages(file);
  ASSERT_GT(messages.size(), 100u);
  EXPECT_EQ(messages.size(), reader->info().message_count);
  for (std::size_t i = 0; i < messages.size(); ++i) {
    ASSERT_EQ(messages[i].sequence, i);
    ASSERT_EQ(messages[i].topic, "mwd/attitude");
  }
  EXPECT_LT(messages.size(), published);
}

TEST_F(RecordFullDiskTest, a_recorder_started_on_a_full_disk_exits_1_and_leaves_no_file) {
  SmallFs fs(512 << 10);
  ASSERT_TRUE(fs.ok()) << fs.error();
  fs.fill();
  const std::string file = fs.file("rec.mcap");
  auto& recorder = start("record", "mwd-record", {"--output", file, "--topic", "mwd/attitude"});
  EXPECT_EQ(recorder.wait_for_exit(30s), 1) << recorder.err();
  EXPECT_NE(recorder.err().find("No space left on device"), std::string::npos) << recorder.err();
  EXPECT_FALSE(std::filesystem::exists(file));
}

}  // namespace
}  // namespace mwd::test
