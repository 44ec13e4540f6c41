// mwd-replay against real processes: a recorded rig session replayed into a fresh solver and
// gateway reproduces the live run bit for bit; rate, topic filter and window; damaged, foreign
// and non-MCAP files.
#include <filesystem>
#include <fstream>
#include <map>

#include "mwd/recorder/record_writer.hpp"
#include "recording_fixture.hpp"

namespace mwd::test {
namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Every value of a logged attitude, compared bit for bit (NaN patterns included).
::testing::AssertionResult same_attitude(const transport::AttitudeMsg& a,
                                         const transport::AttitudeMsg& b) {
  const std::pair<const char*, std::pair<double, double>> doubles[] = {
      {"inclination_deg", {a.inclination_deg, b.inclination_deg}},
      {"azimuth_magnetic_deg", {a.azimuth_magnetic_deg, b.azimuth_magnetic_deg}},
      {"azimuth_true_deg", {a.azimuth_true_deg, b.azimuth_true_deg}},
      {"azimuth_grid_deg", {a.azimuth_grid_deg, b.azimuth_grid_deg}},
      {"toolface_deg", {a.toolface_deg, b.toolface_deg}},
      {"gravity_toolface_deg", {a.gravity_toolface_deg, b.gravity_toolface_deg}},
      {"magnetic_toolface_deg", {a.magnetic_toolface_deg, b.magnetic_toolface_deg}},
      {"total_field_nT", {a.total_field_nT, b.total_field_nT}},
      {"total_gravity_g", {a.total_gravity_g, b.total_gravity_g}},
      {"dip_deg", {a.dip_deg, b.dip_deg}}};
  for (const auto& [name, values] : doubles) {
    if (!same_bits(values.first, values.second)) {
      return ::testing::AssertionFailure() << name << ": " << values.first << " vs "
                                           << values.second << " (sequence " << a.sequence << ")";
    }
  }
  if (a.tool_id != b.tool_id || a.sequence != b.sequence || a.t_sample_ns != b.t_sample_ns ||
      a.toolface_kind != b.toolface_kind || a.qc != b.qc || a.model != b.model) {
    return ::testing::AssertionFailure()
           << "identity, kind, qc or model differ (sequence " << a.sequence << ")";
  }
  return ::testing::AssertionSuccess();
}

// A calibration of tool-1 on the durable topic, published by this process while it lives.
class CalibrationPublisher {
 public:
  bool start(int domain_id) {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id;
    config.qos_file = loopback_qos();
    config.participant_name = "recording-test-calibration";
    auto bus = transport::make_fastdds_bus(config);
    if (!bus.ok()) return false;
    bus_ = std::move(bus).value();
    auto writer = bus_->writer<transport::MagCalibrationMsg>();
    if (!writer.ok()) return false;
    writer_ = std::move(writer).value();
    transport::MagCalibrationMsg msg;
    msg.tool_id = "tool-1";
    msg.offset_counts = {3.0, -2.0, 1.5};
    const double nT_per_count = 1e5 / 1300.0;
    msg.matrix = {nT_per_count * 1.002, 0.001, 0, 0, nT_per_count * 0.998, 0, 0, 0, nT_per_count};
    msg.method = "recording-test";
    msg.t_created_ns = 1;
    return writer_->write(msg).ok();
  }

 private:
  std::unique_ptr<transport::MessageBus> bus_;
  std::unique_ptr<transport::Writer<transport::MagCalibrationMsg>> writer_;
};

class ReplayTest : public RecordingTest {
 protected:
  std::vector<std::string> replay_args(const std::string& file, std::vector<std::string> extra) {
    std::vector<std::string> args{path(file), "--wait-for-readers-s", "15"};
    for (auto& a : extra) args.push_back(std::move(a));
    return args;
  }
};

TEST_F(ReplayTest, a_replayed_rig_session_reproduces_attitudes_and_frames_bit_for_bit) {
  // GIVEN a live run: a calibration of tool-1 on the bus, gateway (pty + log), solver and a
  // recorder of every topic, then 70 samples at 10 Hz (the gateway frames every solution),
  // the first 3 s a steady hold
  CalibrationPublisher calibration;
  ASSERT_TRUE(calibration.start(domain_id_));
  constexpr std::uint64_t kSamples = 70;
  constexpr std::uint64_t kHoldSamples = 30;
  write_file("scenario.yaml", recording_scenario(10.0, kHoldSamples / 10.0));
  const std::vector<std::string> solver_args{"--ref-field-nt", "50000", "--ref-dip-deg", "60"};
  LegacyLine live_line;
  ASSERT_TRUE(live_line.ok());
  auto& live_gateway = start(
      "live-gateway", "mwd-gateway",
      {"--device", live_line.device(), "--tool-id", "tool-1", "--log-store", path("live.sqlite")});
  auto& live_solver = start("live-solver", "mwd-solver", solver_args);
  auto& recorder = start("record", "mwd-record", {"--output", path("live.mcap")});
  ASSERT_TRUE(eventually(
      [&] {
        return live_solver.err().find("calibration 'recording-test' applied") != std::string::npos;
      },
      20s))
      << live_solver.err();
  std::this_thread::sleep_for(1500ms);
  auto& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--scenario", path("scenario.yaml"), "--count", std::to_string(kSamples),
             "--wait-for-readers-s", "10", "--min-readers", "2"});
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  eventually([&] { return log_count("live.sqlite") >= kSamples; }, 10s, 200ms);
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(recorder.stop(), 0) << recorder.err();
  EXPECT_EQ(live_gateway.stop(), 0);
  EXPECT_EQ(live_solver.stop(), 0);
  const auto recorded = file_messages(path("live.mcap"));
  const std::size_t recorded_samples = count_topic(recorded, "mwd/raw_sample");
  ASSERT_EQ(count_topic(recorded, "mwd/mag_calibration"), 1u);
  // The acquisition waited for both of its readers (solver and recorder): nothing is missing.
  ASSERT_EQ(recorded_samples, kSamples) << recorder.err();

  // WHEN only the raw samples and the calibration of that file are replayed at 1x into a fresh
  // solver and gateway on another domain, with a new pty and a new log
  LegacyLine replay_line;
  ASSERT_TRUE(replay_line.ok());
  auto& replay_gateway = start_on(replay_domain_, "replay-gateway", "mwd-gateway",
                                  {"--device", replay_line.device(), "--tool-id", "tool-1",
                                   "--log-store", path("replay.sqlite")});
  auto& replay_solver = start_on(replay_domain_, "replay-solver", "mwd-solver", solver_args);
  std::this_thread::sleep_for(1500ms);
  auto& replay = start_on(
      replay_domain_, "replay", "mwd-replay",
      replay_args("live.mcap", {"--topic", "mwd/raw_sample", "--topic", "mwd/mag_calibration"}));
  ASSERT_EQ(replay.wait_for_exit(60s), 0) << replay.err();
  ASSERT_TRUE(
      eventually([&] { return log_count("replay.sqlite") >= recorded_samples; }, 30s, 200ms))
      << replay_gateway.err() << replay_solver.err();
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(replay_gateway.stop(), 0);
  EXPECT_EQ(replay_solver.stop(), 0);
  EXPECT_NE(replay_solver.err().find("calibration 'recording-test' applied"), std::string::npos);

  // THEN the replay solved every recorded sample, and every solution both runs have is
  // identical to the bit: all of them from the end of the hold on
  auto live_store = open_log("live.sqlite");
  auto replay_store = open_log("replay.sqlite");
  ASSERT_TRUE(live_store && replay_store);
  auto live_rows = live_store->query({});
  auto replay_rows = replay_store->query({});
  ASSERT_TRUE(live_rows.ok() && replay_rows.ok());
  ASSERT_EQ(replay_rows->size(), recorded_samples);
  std::map<std::uint64_t, transport::AttitudeMsg> live_by_sequence, replay_by_sequence;
  for (const auto& row : *live_rows) live_by_sequence[row.attitude.sequence] = row.attitude;
  for (const auto& row : *replay_rows) replay_by_sequence[row.attitude.sequence] = row.attitude;
  ASSERT_EQ(live_by_sequence.rbegin()->first, kSamples - 1);
  ASSERT_EQ(replay_by_sequence.rbegin()->first, kSamples - 1);
  const std::uint64_t first_common =
      std::max(live_by_sequence.begin()->first, replay_by_sequence.begin()->first);
  ASSERT_EQ(first_common, 0u);
  std::size_t compared = 0;
  for (std::uint64_t seq = first_common; seq < kSamples; ++seq) {
    ASSERT_EQ(live_by_sequence.count(seq), 1u) << "live run lacks " << seq;
    ASSERT_EQ(replay_by_sequence.count(seq), 1u) << "replay lacks " << seq;
    EXPECT_TRUE(same_attitude(live_by_sequence.at(seq), replay_by_sequence.at(seq)));
    ++compared;
  }
  EXPECT_EQ(compared, kSamples);

  // AND each line carried one frame per solution, and the far end of the new line received
  // the same frames as the live one, in the same order, for every solution both runs have
  const auto live_frames = live_line.frames();
  const auto replay_frames = replay_line.frames();
  ASSERT_EQ(live_frames.size(), live_by_sequence.size());
  ASSERT_EQ(replay_frames.size(), replay_by_sequence.size());
  for (std::size_t i = 1; i <= compared; ++i) {
    const auto& a = live_frames[live_frames.size() - i];
    const auto& b = replay_frames[replay_frames.size() - i];
    EXPECT_TRUE(same_bits(a.inclination_deg, b.inclination_deg)) << i;
    EXPECT_TRUE(same_bits(a.azimuth_deg, b.azimuth_deg)) << i;
    EXPECT_TRUE(same_bits(a.toolface_deg, b.toolface_deg)) << i;
  }
  EXPECT_EQ(replay_line.stats().bad_bytes, 0u);
  EXPECT_EQ(live_line.stats().bad_bytes, 0u);
}

TEST_F(ReplayTest, rate_two_sends_every_message_in_order_on_a_schedule_half_as_long) {
  // GIVEN a recording of 40 samples at 20 Hz and a reader on the replay domain
  record_acquisition("run.mcap", 40, 20.0);
  RawSampleProbe probe;
  ASSERT_TRUE(probe.start(replay_domain_));
  // WHEN it is replayed at rate 2 with a timing report
  auto& replay =
      start_on(replay_domain_, "replay", "mwd-replay",
               replay_args("run.mcap", {"--rate", "2", "--timing-report", path("timing.csv")}));
  ASSERT_EQ(replay.wait_for_exit(60s), 0) << replay.err();
  // THEN every sample arrives once, in order
  ASSERT_TRUE(eventually([&] { return probe.sequences().size() >= 40; }, 10s));
  std::vector<std::uint64_t> expected(40);
  for (std::uint64_t i = 0; i < 40; ++i) expected[i] = i;
  EXPECT_EQ(probe.sequences(), expected);
  // AND each send was scheduled at half its recorded offset (the schedule, not the clock)
  std::ifstream timing(path("timing.csv"));
  std::string line;
  std::getline(timing, line);
  EXPECT_EQ(line, "log_time_ns,scheduled_ns,actual_ns");
  int rows = 0;
  std::int64_t last_log = 0;
  while (std::getline(timing, line)) {
    std::int64_t log_ns = 0, scheduled_ns = 0, actual_ns = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%ld,%ld,%ld", &log_ns, &scheduled_ns, &actual_ns), 3);
    EXPECT_LE(std::llabs(scheduled_ns - log_ns / 2), 1) << line;
    EXPECT_GE(actual_ns, scheduled_ns) << line;
    last_log = log_ns;
    ++rows;
  }
  EXPECT_EQ(rows, 40);
  EXPECT_GT(last_log, 1'500'000'000);  // 40 samples at 20 Hz: ~1.95 s of log time
  EXPECT_NE(replay.err().find("p99"), std::string::npos) << replay.err();
}

TEST_F(ReplayTest, a_topic_filter_start_offset_and_duration_select_what_is_sent) {
  // GIVEN a recording of the acquisition's raw samples and its health reports
  record_acquisition("run.mcap", 60, 20.0, {"--topic", "mwd/service_health"});
  const auto all = file_messages(path("run.mcap"));
  ASSERT_GE(count_topic(all, "mwd/service_health"), 1u);
  // WHEN only the raw samples from 1 s after the start, for 1 s, are replayed at full speed
  RawSampleProbe probe;
  ASSERT_TRUE(probe.start(replay_domain_));
  auto& replay =
      start_on(replay_domain_, "replay", "mwd-replay",
               replay_args("run.mcap", {"--topic", "mwd/raw_sample", "--start-offset-s", "1",
                                        "--duration-s", "1", "--as-fast-as-possible"}));
  ASSERT_EQ(replay.wait_for_exit(60s), 0) << replay.err();
  // THEN exactly the raw samples logged in [start + 1 s, start + 2 s) arrive, in order, and no
  // health report is published
  auto reader = mcap::Reader::open(path("run.mcap"));
  ASSERT_TRUE(reader.ok());
  const std::uint64_t start_ns = reader->info().start_time_ns;
  std::vector<std::uint64_t> expected;
  for (const auto& m : all) {
    if (m.topic == "mwd/raw_sample" && m.log_time_ns >= start_ns + 1'000'000'000 &&
        m.log_time_ns < start_ns + 2'000'000'000) {
      expected.push_back(m.sequence);
    }
  }
  ASSERT_GE(expected.size(), 15u);
  ASSERT_TRUE(eventually([&] { return probe.sequences().size() >= expected.size(); }, 10s));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(probe.sequences(), expected);
  EXPECT_EQ(replay.err().find("mwd/service_health: "), std::string::npos) << replay.err();
  EXPECT_NE(replay.err().find("mwd/raw_sample: " + std::to_string(expected.size()) + " sent"),
            std::string::npos)
      << replay.err();
}

TEST_F(ReplayTest, a_truncated_file_is_replayed_as_far_as_it_can_be_read_and_reported) {
  // GIVEN a recording cut at 60 % of its size (chunks flushed every 0.2 s)
  record_acquisition("run.mcap", 60, 20.0, {"--flush-interval-s", "0.2", "--compression", "none"});
  std::filesystem::copy_file(path("run.mcap"), path("cut.mcap"));
  std::filesystem::resize_file(path("cut.mcap"),
                               std::filesystem::file_size(path("cut.mcap")) * 6 / 10);
  const auto readable = file_messages(path("cut.mcap"));
  ASSERT_GT(readable.size(), 5u);
  ASSERT_LT(readable.size(), 60u);
  // WHEN it is replayed
  RawSampleProbe probe;
  ASSERT_TRUE(probe.start(replay_domain_));
  auto& replay = start_on(replay_domain_, "replay", "mwd-replay",
                          replay_args("cut.mcap", {"--as-fast-as-possible"}));
  // THEN every readable sample is sent, and the replay says the file was damaged (status 4,
  // incomplete)
  EXPECT_EQ(replay.wait_for_exit(60s), 4) << replay.err();
  ASSERT_TRUE(eventually([&] { return probe.sequences().size() >= readable.size(); }, 10s));
  std::this_thread::sleep_for(300ms);
  std::vector<std::uint64_t> expected;
  for (const auto& m : readable) expected.push_back(m.sequence);
  EXPECT_EQ(probe.sequences(), expected);
  EXPECT_NE(replay.err().find("truncated"), std::string::npos) << replay.err();
}

// Flips a byte in the middle of the records of the second chunk that holds messages; returns
// false when the file has fewer chunks.
bool corrupt_second_chunk(const std::string& file) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | bytes[at + static_cast<std::size_t>(i)];
    return v;
  };
  const auto u32 = [&](std::size_t at) { return static_cast<std::uint32_t>(u64(at) & 0xFFFFFFFF); };
  std::size_t pos = 8;  // after the magic
  int chunks = 0;
  while (pos + 9 <= bytes.size()) {
    const std::uint8_t op = bytes[pos];
    const std::uint64_t length = u64(pos + 1);
    const std::size_t content = pos + 9;
    if (op == 0x06) {  // Chunk: start, end, uncompressed size, crc, compression, records
      const std::size_t compression_len = u32(content + 28);
      const std::size_t records_len_at = content + 32 + compression_len;
      const std::uint64_t records_len = u64(records_len_at);
      if (records_len > 64 && ++chunks == 2) {
        bytes[records_len_at + 8 + records_len / 2] ^= 0xFF;
        f.seekp(0);
        f.write(reinterpret_cast<const char*>(bytes.data()),
                static_cast<std::streamsize>(bytes.size()));
        return static_cast<bool>(f);
      }
    }
    pos = content + length;
  }
  return false;
}

TEST_F(ReplayTest, a_chunk_with_a_crc_mismatch_is_skipped_and_reported_and_the_rest_replayed) {
  // GIVEN an uncompressed recording with a byte flipped inside its second chunk
  record_acquisition("run.mcap", 60, 20.0, {"--flush-interval-s", "0.2", "--compression", "none"});
  std::filesystem::copy_file(path("run.mcap"), path("bad.mcap"));
  ASSERT_TRUE(corrupt_second_chunk(path("bad.mcap")));
  const auto readable = file_messages(path("bad.mcap"));
  ASSERT_GT(readable.size(), 10u);
  ASSERT_LT(readable.size(), 60u);
  // WHEN it is replayed
  RawSampleProbe probe;
  ASSERT_TRUE(probe.start(replay_domain_));
  auto& replay = start_on(replay_domain_, "replay", "mwd-replay",
                          replay_args("bad.mcap", {"--as-fast-as-possible"}));
  // THEN the other chunks' samples are all sent, and the CRC mismatch is named
  EXPECT_EQ(replay.wait_for_exit(60s), 4) << replay.err();
  ASSERT_TRUE(eventually([&] { return probe.sequences().size() >= readable.size(); }, 10s));
  std::this_thread::sleep_for(300ms);
  std::vector<std::uint64_t> expected;
  for (const auto& m : readable) expected.push_back(m.sequence);
  EXPECT_EQ(probe.sequences(), expected);
  EXPECT_NE(replay.err().find("CRC mismatch"), std::string::npos) << replay.err();
}

TEST_F(ReplayTest, a_channel_of_an_unknown_schema_is_refused_and_the_rest_replayed) {
  // GIVEN a file with the recorded raw samples and a channel of a type the rig does not have
  record_acquisition("run.mcap", 20, 20.0);
  const auto raw = file_messages(path("run.mcap"));
  {
    recorder::RecordWriterOptions options;
    options.path = path("mixed.mcap");
    recorder::RecordTopic rig{"mwd/raw_sample", "mwd::idl::RawSample", "idl", {}};
    recorder::RecordTopic vendor{"vendor/thing", "vendor::Thing", "struct Thing { long x; };", {}};
    auto writer = recorder::RecordWriter::open(options, {rig, vendor}, 0);
    ASSERT_TRUE(writer.ok());
    for (const auto& m : raw) {
      recorder::ReceivedSample s{0, m.data, static_cast<std::int64_t>(m.publish_time_ns),
                                 static_cast<std::int64_t>(m.log_time_ns)};
      ASSERT_TRUE((*writer)->write(s).ok());
      s.topic_index = 1;
      ASSERT_TRUE((*writer)->write(s).ok());
    }
    ASSERT_TRUE((*writer)->close().ok());
  }
  // WHEN it is replayed
  RawSampleProbe probe;
  ASSERT_TRUE(probe.start(replay_domain_));
  auto& replay = start_on(replay_domain_, "replay", "mwd-replay",
                          replay_args("mixed.mcap", {"--as-fast-as-possible"}));
  // THEN the foreign channel is refused by name and every raw sample is sent
  EXPECT_EQ(replay.wait_for_exit(60s), 4) << replay.err();
  EXPECT_NE(replay.err().find("unknown schema 'vendor::Thing'"), std::string::npos) << replay.err();
  ASSERT_TRUE(eventually([&] { return probe.sequences().size() >= 20; }, 10s));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(probe.sequences().size(), 20u);
}

TEST_F(ReplayTest, a_file_that_is_not_mcap_fails_with_a_clear_message) {
  // GIVEN a text file
  write_file("notes.mcap", "these are not the recordings you are looking for\n");
  // WHEN it is replayed, and a missing file too
  auto status = run("replay", "mwd-replay", {path("notes.mcap")});
  auto missing = run("missing", "mwd-replay", {path("nothing.mcap")});
  // THEN both fail before publishing, saying why
  EXPECT_EQ(status, 1);
  EXPECT_NE(ChildProcess::read_file(path("replay.err")).find("is not an MCAP file"),
            std::string::npos)
      << ChildProcess::read_file(path("replay.err"));
  EXPECT_NE(missing, 0);
  EXPECT_NE(missing, std::optional<int>{});
}

}  // namespace
}  // namespace mwd::test
