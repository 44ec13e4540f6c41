// The rig end to end: mwd-acquisition, mwd-solver and mwd-gateway as real processes on a private
// DDS domain, the serial line on a real pty, the log store a real SQLite file.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "rig_fixture.hpp"
#include "rig_truth.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

class RigEndToEndTest : public RigTest {
 protected:
  // Waits until the log store holds `expected` rows (of `tool`, or all).
  bool wait_for_log(std::uint64_t expected, const std::string& tool = {},
                    std::chrono::milliseconds timeout = 30s) {
    return eventually([&] { return log_count("log.sqlite", tool) >= expected; }, timeout, 200ms);
  }
};

TEST_F(RigEndToEndTest, frames_and_log_store_match_the_simulated_truth) {
  // GIVEN the rig on a pty, a noise-free tool and a known scenario of 200 samples at 50 Hz
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("scenario.yaml", noise_free_scenario(kOneTool));
  auto& gateway =
      start("gateway", "mwd-gateway",
            {"--device", line.device(), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  auto& solver = start("solver", "mwd-solver", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  std::this_thread::sleep_for(1500ms);  // discovery, so that no sample precedes the solver
  // WHEN the acquisition publishes its samples and stops
  auto& acquisition = start("acquisition", "mwd-acquisition",
                            {"--scenario", path("scenario.yaml"), "--count", "200", "--truth-csv",
                             path("truth.csv"), "--wait-for-readers-s", "10"});
  ASSERT_EQ(acquisition.wait_for_exit(30s), 0) << acquisition.err();
  ASSERT_TRUE(wait_for_log(200)) << "log holds " << log_count("log.sqlite") << "\n"
                                 << gateway.err() << solver.err();
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  EXPECT_EQ(solver.stop(), 0) << solver.err();

  // THEN the log store holds every solution, once, with the true values
  const auto truth = read_truth(path("truth.csv"));
  ASSERT_EQ(truth.count("tool-1"), 1u);
  ASSERT_EQ(truth.at("tool-1").size(), 200u);
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), 200u);
  std::set<std::uint64_t> sequences;
  for (const auto& row : *rows) {
    const auto& a = row.attitude;
    sequences.insert(a.sequence);
    const Truth& t = truth.at("tool-1").at(a.sequence);
    EXPECT_NEAR(a.inclination_deg, t.inclination_deg, 2e-6) << a.sequence;
    EXPECT_LT(angle_error_deg(a.azimuth_magnetic_deg, t.azimuth_deg), 2e-6) << a.sequence;
    EXPECT_LT(angle_error_deg(a.toolface_deg, reported_toolface_deg(t)), 2e-6) << a.sequence;
    EXPECT_EQ(a.toolface_kind, t.inclination_deg < 2.0 ? 1 : 0) << a.sequence;
  }
  EXPECT_EQ(sequences.size(), 200u);
  EXPECT_EQ(*sequences.begin(), truth.at("tool-1").begin()->first);

  // AND every frame at the far end of the line is one of the true attitudes, to 0.1 deg
  const auto frames = line.frames();
  ASSERT_GE(frames.size(), 20u);
  EXPECT_EQ(line.stats().bad_bytes, 0u);
  EXPECT_EQ(line.stats().rejected_frames, 0u);
  for (const auto& frame : frames) {
    bool matched = false;
    for (const auto& [seq, t] : truth.at("tool-1")) {
      if (std::abs(frame.inclination_deg - t.inclination_deg) <= 0.0501 &&
          angle_error_deg(frame.azimuth_deg, t.azimuth_deg) <= 0.0501 &&
          angle_error_deg(frame.toolface_deg, reported_toolface_deg(t)) <= 0.0501) {
        matched = true;
        break;
      }
    }
    EXPECT_TRUE(matched) << "frame " << frame.inclination_deg << " " << frame.azimuth_deg << " "
                         << frame.toolface_deg << " matches no true attitude";
  }
}

TEST_F(RigEndToEndTest, serves_several_tools_at_once) {
  // GIVEN three tools in one scenario and a gateway whose line carries tool-2
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("scenario.yaml", noise_free_scenario(R"(  - id: tool-1
    program: [{inclination_deg: 10, azimuth_deg: 10, toolface_deg: 10, hold_s: 10}]
  - id: tool-2
    program: [{inclination_deg: 20, azimuth_deg: 120, toolface_deg: 220, hold_s: 10}]
  - id: tool-3
    program: [{inclination_deg: 60, azimuth_deg: 250, toolface_deg: 330, hold_s: 10}]
)"));
  auto& gateway =
      start("gateway", "mwd-gateway",
            {"--device", line.device(), "--tool-id", "tool-2", "--log-store", path("log.sqlite")});
  auto& solver = start("solver", "mwd-solver", {});
  std::this_thread::sleep_for(1500ms);
  // WHEN 100 samples of each are published
  auto& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--scenario", path("scenario.yaml"), "--count", "100", "--wait-for-readers-s", "10"});
  ASSERT_EQ(acquisition.wait_for_exit(30s), 0) << acquisition.err();
  ASSERT_TRUE(wait_for_log(300)) << gateway.err() << solver.err();
  EXPECT_EQ(gateway.stop(), 0);
  EXPECT_EQ(solver.stop(), 0);
  // THEN each tool has its own 100 solutions with its own attitude, and the line only tool-2's
  const std::map<std::string, Truth> held{
      {"tool-1", {10, 10, 10}}, {"tool-2", {20, 120, 220}}, {"tool-3", {60, 250, 330}}};
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  for (const auto& [tool, t] : held) {
    log_store::LogStore::Query query;
    query.tool_id = tool;
    auto rows = store->query(query);
    ASSERT_TRUE(rows.ok());
    ASSERT_EQ(rows->size(), 100u) << tool;
    for (const auto& row : *rows) {
      EXPECT_NEAR(row.attitude.inclination_deg, t.inclination_deg, 1e-6) << tool;
      EXPECT_LT(angle_error_deg(row.attitude.azimuth_magnetic_deg, t.azimuth_deg), 1e-6) << tool;
    }
  }
  const auto frames = line.frames();
  ASSERT_FALSE(frames.empty());
  for (const auto& frame : frames) {
    EXPECT_NEAR(frame.inclination_deg, 20.0, 0.0501);
    EXPECT_NEAR(frame.azimuth_deg, 120.0, 0.0501);
    EXPECT_NEAR(frame.toolface_deg, 220.0, 0.0501);
  }
}

TEST_F(RigEndToEndTest, solver_and_gateway_that_start_late_join_the_running_rig) {
  // GIVEN an acquisition already publishing (10 s of samples at 50 Hz)
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("scenario.yaml", noise_free_scenario(kOneTool));
  auto& acquisition = start("acquisition", "mwd-acquisition",
                            {"--scenario", path("scenario.yaml"), "--count", "500"});
  std::this_thread::sleep_for(2s);
  // WHEN the solver and then the gateway start late
  auto& solver = start("solver", "mwd-solver", {});
  std::this_thread::sleep_for(2s);
  auto& gateway =
      start("gateway", "mwd-gateway",
            {"--device", line.device(), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  ASSERT_EQ(acquisition.wait_for_exit(30s), 0) << acquisition.err();
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  EXPECT_EQ(solver.stop(), 0) << solver.err();
  // THEN from the moment each joined, nothing is missing: the log's sequence numbers run
  // without a gap up to the last sample, and frames reach the line
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  ASSERT_GT(rows->size(), 50u);
  std::set<std::uint64_t> sequences;
  for (const auto& row : *rows) sequences.insert(row.attitude.sequence);
  EXPECT_EQ(*sequences.rbegin(), 499u);
  EXPECT_EQ(*sequences.rbegin() - *sequences.begin() + 1, sequences.size());
  EXPECT_FALSE(line.frames().empty());
}

TEST_F(RigEndToEndTest, gateway_restarted_mid_run_logs_every_solution_once) {
  // GIVEN the whole rig running
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  // 25 Hz: the gap while the gateway is down stays well inside the writer's kept history (100).
  write_file("scenario.yaml", noise_free_scenario(kOneTool, 25.0));
  const std::vector<std::string> gateway_args{"--device", line.device(), "--tool-id",
                                              "tool-1",   "--log-store", path("log.sqlite")};
  auto* gateway = &start("gateway-1", "mwd-gateway", gateway_args);
  auto& solver = start("solver", "mwd-solver", {});
  std::this_thread::sleep_for(1500ms);
  auto& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--scenario", path("scenario.yaml"), "--count", "200", "--wait-for-readers-s", "10"});
  // WHEN the gateway is stopped and started again while samples flow
  ASSERT_TRUE(wait_for_log(25)) << gateway->err();
  ASSERT_EQ(gateway->stop(), 0) << gateway->err();
  const std::uint64_t before_restart = log_count("log.sqlite");
  const std::size_t frames_before = line.frames().size();
  std::this_thread::sleep_for(1s);
  gateway = &start("gateway-2", "mwd-gateway", gateway_args);
  ASSERT_EQ(acquisition.wait_for_exit(30s), 0) << acquisition.err();
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(gateway->stop(), 0) << gateway->err();
  EXPECT_EQ(solver.stop(), 0);
  // THEN every solution is logged exactly once, those solved while the gateway was down
  // included (its history reader gets what the solver kept), and frames resumed on the line
  ASSERT_GT(before_restart, 20u);
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  std::multiset<std::uint64_t> sequences;
  for (const auto& row : *rows) sequences.insert(row.attitude.sequence);
  EXPECT_EQ(*sequences.begin(), 0u);
  EXPECT_EQ(*sequences.rbegin(), 199u);
  EXPECT_EQ(sequences.size(), 200u);  // nothing missed while the gateway was down
  for (std::uint64_t s : sequences) EXPECT_EQ(sequences.count(s), 1u) << "sequence " << s;
  EXPECT_GT(rows->size(), before_restart);
  EXPECT_GT(line.frames().size(), frames_before);
}

TEST_F(RigEndToEndTest, gateway_killed_repeatedly_at_100_hz_logs_every_solution_once) {
  // GIVEN the whole rig at 100 Hz (the solver keeps 500 solutions a tool: 5 s). A killed
  // participant says no goodbye: the profiles' 3 s lease is what lets the restarted gateway,
  // which reuses its ports, receive at all (with the 20 s default it got nothing for 20 s).
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("scenario.yaml", noise_free_scenario(kOneTool, 100.0));
  const std::vector<std::string> gateway_args{"--device", line.device(), "--tool-id",
                                              "tool-1",   "--log-store", path("log.sqlite")};
  int generation = 0;
  auto* gateway = &start("gateway-0", "mwd-gateway", gateway_args);
  auto& solver = start("solver", "mwd-solver", {});
  std::this_thread::sleep_for(1500ms);
  constexpr std::uint64_t kSamples = 2500;
  auto& acquisition = start("acquisition", "mwd-acquisition",
                            {"--scenario", path("scenario.yaml"), "--count",
                             std::to_string(kSamples), "--wait-for-readers-s", "10"});
  ASSERT_TRUE(wait_for_log(50)) << gateway->err();
  // WHEN the gateway is killed without warning five times, each outage 0 to 3 s (seeded), the
  // next kill 0.5 to 2 s after the restarted one has caught up (the log holds every sequence up
  // to its newest). A gateway killed before that adds its life to the outage: one restarted 2 s
  // after a kill and killed 0.8 s after its start had committed nothing (a restarted gateway is
  // matched some 0.7 s after it starts, later within the dead one's 3 s lease, and commits
  // every 200 ms), which made the outage 5.4 s, beyond the kept history (docs/RIG.md: the next
  // kill before the rig recovered, not guaranteed).
  const auto caught_up_beyond = [&](std::uint64_t logged) {
    auto store = open_log("log.sqlite");
    if (!store) return false;
    auto rows = store->query({});
    if (!rows.ok() || rows->size() <= logged) return false;
    std::uint64_t newest = 0;
    for (const auto& row : *rows) newest = std::max(newest, row.attitude.sequence);
    return rows->size() == newest + 1;
  };
  std::mt19937 random(13);
  for (int kill = 0; kill < 5; ++kill) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500 + random() % 1500));
    gateway->send(SIGKILL);
    ASSERT_TRUE(gateway->wait_for_exit(5s).has_value());
    std::this_thread::sleep_for(std::chrono::milliseconds(random() % 3000));
    const std::uint64_t logged = log_count("log.sqlite");
    gateway = &start("gateway-" + std::to_string(++generation), "mwd-gateway", gateway_args);
    ASSERT_TRUE(eventually([&] { return caught_up_beyond(logged); }, 20s, 100ms))
        << "restarted gateway " << generation << " did not catch up within 20 s\n"
        << gateway->err();
  }
  const std::size_t frames_before_last_restart = line.frames().size();
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  // THEN every solution is in the log store exactly once, and the line carries frames again
  wait_for_log(kSamples, {}, 20s);
  EXPECT_GT(line.frames().size(), frames_before_last_restart);
  EXPECT_EQ(gateway->stop(), 0) << gateway->err();
  EXPECT_EQ(solver.stop(), 0);
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  std::multiset<std::uint64_t> sequences;
  for (const auto& row : *rows) sequences.insert(row.attitude.sequence);
  EXPECT_EQ(sequences.size(), kSamples);
  std::vector<std::uint64_t> missing, twice;
  for (std::uint64_t s = 0; s < kSamples; ++s) {
    if (sequences.count(s) == 0) missing.push_back(s);
    if (sequences.count(s) > 1) twice.push_back(s);
  }
  std::ostringstream ranges;  // the missing sequences as ranges, to see each outage's gap
  for (std::size_t i = 0; i < missing.size(); ++i) {
    std::size_t j = i;
    while (j + 1 < missing.size() && missing[j + 1] == missing[j] + 1) ++j;
    ranges << " " << missing[i] << "-" << missing[j];
    i = j;
  }
  EXPECT_TRUE(missing.empty()) << missing.size() << " missing:" << ranges.str();
  EXPECT_TRUE(twice.empty()) << twice.size() << " twice";
}

}  // namespace
}  // namespace mwd::test
