// The rig with its log store on a small real file system that fills and then frees (a tmpfs
// filled by a filler file, freed by deleting it): mwd-acquisition (2 tools at 100 Hz),
// mwd-solver and mwd-gateway as real processes, the line a real pty. While the disk is full the
// line keeps its frames and the gateway's health counts the failed writes and the growing
// backlog; once freed, every attitude is logged exactly once, or, when the backlog overflowed,
// exactly what the gateway reports as shed is missing, and those are the store's gaps.
#include <iostream>
#include <mutex>
#include <regex>
#include <set>

#include "mwd/messages/sequence_gaps.hpp"
#include "mwd/test/small_fs.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "rig_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kSamples = 2000;  // per tool: 20 s at 100 Hz

constexpr const char* kTwoTools = R"(  - id: tool-1
    program: [{inclination_deg: 10, azimuth_deg: 10, toolface_deg: 10, hold_s: 30}]
  - id: tool-2
    program: [{inclination_deg: 20, azimuth_deg: 120, toolface_deg: 220, hold_s: 30}]
)";

// "key=123" in a health detail text.
std::optional<std::uint64_t> field(const std::string& detail, const std::string& key) {
  const std::regex pattern("(^| )" + key + "=([0-9]+)");
  std::smatch m;
  if (!std::regex_search(detail, m, pattern)) return std::nullopt;
  return std::stoull(m[2].str());
}
// "key=text" up to the next space.
std::string word(const std::string& text, const std::string& key) {
  const std::regex pattern("(^| )" + key + "=([^ \\n]*)");
  std::smatch m;
  if (!std::regex_search(text, m, pattern)) return {};
  return m[2].str();
}

class RigDiskTest : public RigTest {
 protected:
  void SetUp() override {
    RigTest::SetUp();
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id_;
    config.qos_file = loopback_qos();
    config.participant_name = "rig-disk-test";
    auto bus = transport::make_fastdds_bus(config);
    ASSERT_TRUE(bus.ok()) << bus.status().message();
    bus_ = std::move(bus).value();
    auto sub = bus_->subscribe<transport::ServiceHealthMsg>(
        [this](const transport::ServiceHealthMsg& m, const transport::ReceiveInfo&) {
          if (m.service != "mwd-gateway") return;
          const std::lock_guard<std::mutex> lock(mutex_);
          health_ = m.detail;
          const auto errors = field(m.detail, "log_write_errors");
          if (errors && *errors > 0) {
            max_pending_ = std::max(max_pending_, field(m.detail, "log_pending").value_or(0));
          }
        });
    ASSERT_TRUE(sub.ok()) << sub.status().message();
    health_sub_ = std::move(sub).value();
  }
  void TearDown() override {
    health_sub_.reset();
    bus_.reset();
    RigTest::TearDown();
  }

  std::optional<std::uint64_t> health(const std::string& key) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return field(health_, key);
  }
  std::uint64_t max_pending_while_failing() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return max_pending_;
  }

  // Starts the rig with the store on fs; returns the gateway.
  ChildProcess& start_rig(const SmallFs& fs, LegacyLine& line, std::vector<std::string> extra) {
    write_file("scenario.yaml", noise_free_scenario(kTwoTools, 100.0));
    std::vector<std::string> args{"--device",    line.device(), "--tool-id",
                                  "tool-1",      "--log-store", fs.file("log.sqlite"),
                                  "--log-level", "info",        "--health-interval-ms",
                                  "200"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto& gateway = start("gateway", "mwd-gateway", args);
    start("solver", "mwd-solver", {});
    std::this_thread::sleep_for(1500ms);  // discovery, so that no sample precedes the solver
    start("acquisition", "mwd-acquisition",
          {"--scenario", path("scenario.yaml"), "--count", std::to_string(kSamples),
           "--wait-for-readers-s", "10"});
    return gateway;
  }

  std::uint64_t store_count(const SmallFs& fs, const std::string& tool = {}) {
    log_store::LogStoreConfig config;
    config.path = fs.file("log.sqlite");
    config.read_only = true;
    auto store = log_store::LogStore::open(config);
    if (!store.ok()) return 0;
    auto n = store.value()->count(tool);
    return n.ok() ? *n : 0;
  }

  // Fills the disk until the gateway reports failed writes and a backlog of at least `pending`
  // (or, with `shed`, that many shed), checking that frames still reach the line meanwhile.
  void hold_disk_full(SmallFs& fs, LegacyLine& line, ChildProcess& gateway,
                      const std::string& counter, std::uint64_t at_least) {
    ASSERT_TRUE(eventually([&] { return store_count(fs) >= 200; }, 20s)) << gateway.err();
    ASSERT_GT(fs.fill(), 0u);
    ASSERT_TRUE(eventually([&] { return health("log_write_errors").value_or(0) > 0; }, 20s))
        << gateway.err();
    const std::size_t frames_when_failing = line.frames().size();
    ASSERT_TRUE(eventually([&] { return health(counter).value_or(0) >= at_least; }, 20s))
        << counter << " never reached " << at_least << "\n"
        << gateway.err();
    // THEN while the disk is full the line keeps its frames, and the writes keep failing
    std::cout << "disk full: " << line.frames().size() - frames_when_failing
              << " frames on the line after the first failed write, log_write_errors="
              << health("log_write_errors").value_or(0)
              << " log_pending=" << health("log_pending").value_or(0)
              << " log_shed=" << health("log_shed").value_or(0) << "\n";
    EXPECT_GT(line.frames().size(), frames_when_failing + 50);
    EXPECT_GT(health("log_write_errors").value_or(0), 1u);
    EXPECT_EQ(line.stats().bad_bytes, 0u);
    fs.free_space();
  }

  // Every tool's sequences in the store, and the store's gaps as "tool:first-last;..." text.
  // Every attitude the solver made of the kSamples samples of each tool is logged once, no gap.
  void expect_every_attitude_logged_once(const SmallFs& fs) {
    std::string gaps;
    const auto sequences = logged(fs, gaps);
    ASSERT_EQ(sequences.size(), 2u);
    for (const auto& [tool, s] : sequences) {
      EXPECT_EQ(s.size(), kSamples) << tool;
      EXPECT_EQ(*s.begin(), 0u) << tool;
      EXPECT_EQ(*s.rbegin(), kSamples - 1) << tool;
    }
    EXPECT_EQ(gaps, "");
  }

  std::map<std::string, std::set<std::uint64_t>> logged(const SmallFs& fs, std::string& gaps) {
    std::map<std::string, std::set<std::uint64_t>> out;
    log_store::LogStoreConfig config;
    config.path = fs.file("log.sqlite");
    config.read_only = true;
    auto store = log_store::LogStore::open(config);
    EXPECT_TRUE(store.ok()) << store.status().message();
    if (!store.ok()) return out;
    auto rows = store.value()->query({});
    EXPECT_TRUE(rows.ok());
    for (const auto& row : *rows) {
      EXPECT_TRUE(out[row.attitude.tool_id].insert(row.attitude.sequence).second)
          << row.attitude.tool_id << " " << row.attitude.sequence << " logged twice";
    }
    auto stored = store.value()->sequence_gaps();
    EXPECT_TRUE(stored.ok());
    std::map<std::string, messages::SequenceTrack> tracks;
    for (const auto& g : *stored) tracks[g.tool_id].gaps.push_back(g.gap);
    gaps = messages::SequenceGaps::describe_tracks(tracks, 1000);
    return out;
  }

  std::unique_ptr<transport::MessageBus> bus_;
  std::unique_ptr<transport::Subscription> health_sub_;
  std::mutex mutex_;
  std::string health_;
  std::uint64_t max_pending_ = 0;
};

// The missing sequences of 0..n-1, as "tool:first-last,...;..." (SequenceGaps' form).
std::string missing_text(const std::map<std::string, std::set<std::uint64_t>>& logged,
                         std::uint64_t n) {
  std::map<std::string, messages::SequenceTrack> tracks;
  for (const auto& [tool, sequences] : logged) {
    for (std::uint64_t s = 0; s < n; ++s) {
      if (sequences.count(s) != 0) continue;
      auto& gaps = tracks[tool].gaps;
      if (!gaps.empty() && gaps.back().last + 1 == s) {
        gaps.back().last = s;
      } else {
        gaps.push_back({s, s, 0, 0, 0});
      }
    }
  }
  return messages::SequenceGaps::describe_tracks(tracks, 1000);
}

TEST_F(RigDiskTest, a_full_disk_holds_the_backlog_and_every_attitude_is_logged_once_after) {
  // GIVEN the rig logging to a 16 MiB tmpfs
  SmallFs fs(16 << 20);
  ASSERT_TRUE(fs.ok()) << fs.error();
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway = start_rig(fs, line, {});
  // WHEN the disk is full until the backlog holds 600 attitudes (3 s of both tools), then freed
  hold_disk_full(fs, line, gateway, "log_pending", 600);
  ASSERT_TRUE(eventually([&] { return store_count(fs) >= 2 * kSamples; }, 40s))
      << store_count(fs) << "\n"
      << gateway.err();
  ASSERT_EQ(gateway.stop(), 0) << gateway.err();
  // THEN every attitude the solver made of the 2000 samples of each tool is logged once, no gap
  expect_every_attitude_logged_once(fs);
  EXPECT_GE(max_pending_while_failing(), 600u);
  // AND the gateway said so: the failure (rate-limited), the recovery, nothing shed
  const std::string err = gateway.err();
  EXPECT_NE(err.find("SQLITE_FULL"), std::string::npos) << err;
  EXPECT_NE(err.find("writing again after"), std::string::npos) << err;
  EXPECT_EQ(word(err, "log_shed"), "0");
  EXPECT_EQ(word(err, "log_shed_ranges"), "none");
}

TEST_F(RigDiskTest, an_overflowing_backlog_leaves_exactly_the_shed_ranges_as_gaps) {
  // GIVEN the rig with a backlog of 300 attitudes (1.5 s of both tools)
  SmallFs fs(16 << 20);
  ASSERT_TRUE(fs.ok()) << fs.error();
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway = start_rig(fs, line, {"--log-max-backlog", "300"});
  // WHEN the disk is full until 400 attitudes were shed, then freed
  hold_disk_full(fs, line, gateway, "log_shed", 400);
  ASSERT_TRUE(eventually(
      [&] {
        const auto shed = health("log_shed");
        return shed && store_count(fs) + *shed >= 2 * kSamples && health("log_pending") == 0u;
      },
      40s))
      << gateway.err();
  ASSERT_EQ(gateway.stop(), 0) << gateway.err();
  // THEN the gateway's final report of what it shed, the store's gaps and what is really
  // missing of the 2000 samples of each tool are the same ranges
  const std::string err = gateway.err();
  const std::size_t at_shutdown = err.rfind("at shutdown:");
  ASSERT_NE(at_shutdown, std::string::npos) << err;
  const std::string report = err.substr(at_shutdown);
  const std::string shed_ranges = word(report, "log_shed_ranges");
  std::string gaps;
  const auto sequences = logged(fs, gaps);
  ASSERT_EQ(sequences.size(), 2u);
  EXPECT_NE(shed_ranges, "none");
  EXPECT_EQ(gaps, shed_ranges);
  EXPECT_EQ(missing_text(sequences, kSamples), shed_ranges);
  EXPECT_EQ(word(report, "gap_ranges"), shed_ranges);
  // AND the count is the same, and no more than the backlog was ever pending
  std::uint64_t missing = 0;
  for (const auto& [tool, s] : sequences) {
    missing += kSamples - s.size();
    EXPECT_EQ(*s.rbegin(), kSamples - 1) << tool;
  }
  EXPECT_EQ(std::to_string(missing), word(report, "log_shed"));
  std::cout << "shed " << missing << ": " << shed_ranges << "\n";
  // (survey stations wait in the backlog too, beside the attitudes, never shed)
  EXPECT_LE(max_pending_while_failing(), 300u + std::stoull(word(report, "survey_stations")));
  EXPECT_NE(err.find("backlog of 300 attitudes full"), std::string::npos) << err;
}

TEST_F(RigDiskTest, a_gateway_started_on_a_full_disk_frames_the_line_and_logs_everything_later) {
  // GIVEN the disk full before the rig starts (the store cannot even be created)
  SmallFs fs(16 << 20);
  ASSERT_TRUE(fs.ok()) << fs.error();
  ASSERT_GT(fs.fill(), 0u);
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  // WHEN the rig runs: the gateway starts all the same, and frames
  auto& gateway = start_rig(fs, line, {});
  ASSERT_TRUE(eventually([&] { return line.frames().size() >= 200; }, 20s)) << gateway.err();
  EXPECT_GT(health("log_write_errors").value_or(0), 0u) << gateway.err();
  EXPECT_GT(health("log_pending").value_or(0), 200u) << gateway.err();
  EXPECT_NE(gateway.err().find("its file system is full; framing the line"), std::string::npos);
  // AND when the space comes back, the store opens and gets the backlog and the rest
  fs.free_space();
  ASSERT_TRUE(eventually([&] { return store_count(fs) >= 2 * kSamples; }, 40s))
      << store_count(fs) << "\n"
      << gateway.err();
  ASSERT_EQ(gateway.stop(), 0) << gateway.err();
  // THEN every attitude is logged once, with no gap
  expect_every_attitude_logged_once(fs);
  EXPECT_EQ(word(gateway.err(), "log_shed"), "0");
}

}  // namespace
}  // namespace mwd::test
