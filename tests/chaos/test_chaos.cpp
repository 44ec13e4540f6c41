// The chaos driver: the whole rig as separate processes (mwd-acquisition with several
// simulated tools at 100 Hz, mwd-solver, mwd-gateway on a real pty with its SQLite log store,
// mwd-record writing MCAP, mwd-rig-depth) on the test's own domain over UDP loopback. One
// service at a time is killed with SIGKILL at a seeded random moment and restarted after an
// outage of 0 to 3 s; the next kill comes once the rig has recovered (one fault at a time).
// At the end the log store, the survey stations, the recordings, the serial line and
// /dev/shm are checked against an observer that is never killed (chaos_observer.hpp).
//
// MWD_CHAOS_KILLS (default 12), MWD_CHAOS_SEED (default 13), MWD_CHAOS_TOOLS (default 3),
// MWD_CHAOS_SERVICES (default all five), MWD_CHAOS_MAX_OUTAGE_MS (default 3000):
// tests/chaos/run_chaos.sh sets them. MWD_CHAOS_MINUTES makes it a soak (tests/chaos/run_soak.sh):
// kills go on for that long, the services' memory and descriptors are sampled every
// MWD_CHAOS_SAMPLE_S (default 30) into resources.csv (or MWD_CHAOS_RESOURCES), and the services
// never killed must not grow.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <iterator>
#include <limits>
#include <random>

#include "../integration/rig_fixture.hpp"
#include "chaos_checks.hpp"
#include "chaos_observer.hpp"
#include "log_follower.hpp"
#include "process_resources.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

enum Service { kAcquisition, kSolver, kGateway, kRecorder, kRigDepth, kServices };
constexpr const char* kNames[kServices] = {"acquisition", "solver", "gateway", "recorder",
                                           "rig-depth"};

struct ResourceSample {
  double seconds;  // since the kills began
  Service service;
  int generation;  // 0 for a service never restarted
  ProcessResources resources;
};

unsigned env_or(const char* name, unsigned fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? static_cast<unsigned>(std::stoul(value)) : fallback;
}

// MWD_CHAOS_SERVICES: the services to kill, comma-separated names (default all five).
std::vector<Service> services_to_kill(std::string& error) {
  const char* value = std::getenv("MWD_CHAOS_SERVICES");
  std::vector<Service> out;
  std::stringstream list(
      value != nullptr && *value != '\0' ? value : "acquisition,solver,gateway,recorder,rig-depth");
  for (std::string name; std::getline(list, name, ',');) {
    const auto* found = std::find(std::begin(kNames), std::end(kNames), name);
    if (found == std::end(kNames)) {
      error = "MWD_CHAOS_SERVICES: unknown service '" + name + "'";
      return {};
    }
    out.push_back(static_cast<Service>(found - std::begin(kNames)));
  }
  return out;
}

// Tools holding still for 1 s between moves (the solver's 50-sample window makes stations).
std::string scenario(unsigned tools) {
  std::ostringstream out;
  for (unsigned i = 1; i <= tools; ++i) {
    out << "  - id: tool-" << i << R"(
    at_end: loop
    program:
      - {inclination_deg: )"
        << 20 + 5 * i << ", azimuth_deg: " << 40 * i << R"(, toolface_deg: 132.1, hold_s: 1}
      - {inclination_deg: 45, azimuth_deg: 200, toolface_deg: 10, ramp_s: 1, hold_s: 1}
      - {inclination_deg: 10, azimuth_deg: 300, toolface_deg: 50, ramp_s: 1, hold_s: 1}
)";
  }
  return noise_free_scenario(out.str(), 100.0);
}

class ChaosTest : public RigTest {
 protected:
  ChildProcess& start_service(Service s) {
    const std::string label = std::string(kNames[s]) + "-" + std::to_string(generation_[s]);
    switch (s) {
      case kAcquisition:
        return start(label, "mwd-acquisition",
                     {"--scenario", path("scenario.yaml"), "--count", "0"});
      case kSolver:
        return start(label, "mwd-solver",
                     {"--ref-field-nt", "50000", "--ref-dip-deg", "60", "--journal",
                      path("solver.journal")});
      case kGateway:
        return start(label, "mwd-gateway",
                     {"--device", line_->device(), "--tool-id", "tool-1", "--log-store",
                      path("log.sqlite")});
      case kRecorder:
        return start(label, "mwd-record",
                     {"--output", recording(generation_[s]), "--topic", "mwd/attitude", "--topic",
                      "mwd/survey_station"});
      case kRigDepth:
      default:
        return start(label, "mwd-rig-depth",
                     {"--scenario", path("scenario.yaml"), "--tool", "tool-1"});
    }
  }
  std::string recording(int generation) const {
    return path("rec-" + std::to_string(generation) + ".mcap");
  }

  // The shared-memory files the service maps now (none expected over UDP).
  void note_shm(Service s) {
    for (const auto& file : mapped_shm_files(services_[s]->pid())) shm_seen_.insert(file);
  }

  std::optional<LegacyLine> line_;
  ChaosObserver observer_;
  ChildProcess* services_[kServices] = {};
  int generation_[kServices] = {};
  std::set<std::string> shm_seen_;
  std::set<AttitudeKey> lost_for_good_;  // given up on after a kill; the final check names them

  // The observer, the gateway and the solver, then the acquisition with `tools` at 100 Hz once
  // discovery had time; returns once the log holds `logged` attitudes.
  void start_observed_rig(unsigned tools, std::uint64_t logged) {
    line_.emplace();
    ASSERT_TRUE(line_->ok());
    write_file("scenario.yaml", scenario(tools));
    ASSERT_EQ(observer_.start(domain_id_, loopback_qos()), "");
    for (Service s : {kGateway, kSolver}) services_[s] = &start_service(s);
    std::this_thread::sleep_for(1500ms);
    services_[kAcquisition] = &start_service(kAcquisition);
    ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= logged; }, 60s, 200ms))
        << services_[kGateway]->err() << services_[kSolver]->err();
  }

  // After an outage of the gateway longer than the kept history, with the acquisition stopped:
  // the log misses one range of sequences per tool, and every other solution the observer
  // received is logged once (waited for: the kept history arrives first). Stops the gateway
  // and the solver; returns the missing sequences of each tool.
  std::map<std::string, std::vector<std::uint64_t>> expect_one_gap_per_tool(std::size_t tools) {
    const auto observed = observer_.attitude_keys();
    std::map<std::string, std::vector<std::uint64_t>> missing;
    const auto one_gap_each = [&] {
      missing.clear();
      for (const auto& [tool, seq, t] : missing_from_log(path("log.sqlite"), observed)) {
        missing[tool].push_back(seq);
      }
      if (missing.size() != tools) return false;
      for (const auto& [tool, seqs] : missing) {
        if (seqs.back() - seqs.front() + 1 != seqs.size()) return false;
      }
      return true;
    };
    eventually(one_gap_each, 60s, 500ms);
    EXPECT_EQ(services_[kGateway]->stop(), 0) << services_[kGateway]->err();
    EXPECT_EQ(services_[kSolver]->stop(), 0);
    const std::set<AttitudeKey> lost = missing_from_log(path("log.sqlite"), observed);
    EXPECT_TRUE(one_gap_each()) << lost.size() << " missing:"
                                << describe_keys(
                                       std::vector<AttitudeKey>(lost.begin(), lost.end()));
    const LoggedAttitudes logged = read_logged(path("log.sqlite"));
    for (const auto& [key, n] : logged.count) EXPECT_EQ(n, 1) << std::get<0>(key);
    for (const auto& [tool, seqs] : missing) {
      std::cout << "gap of " << tool << ": " << seqs.front() << "-" << seqs.back() << " ("
                << seqs.size() << " solutions)" << std::endl;
    }
    return missing;
  }
};

TEST_F(ChaosTest, sigkill_of_any_service_loses_and_duplicates_nothing) {
  const unsigned seed = env_or("MWD_CHAOS_SEED", 13), tools = env_or("MWD_CHAOS_TOOLS", 3),
                 max_outage_ms = env_or("MWD_CHAOS_MAX_OUTAGE_MS", 3000),
                 minutes = env_or("MWD_CHAOS_MINUTES", 0),
                 sample_s = std::max(1u, env_or("MWD_CHAOS_SAMPLE_S", 30));
  // A soak kills for its minutes, however many kills that makes.
  const unsigned kills =
      minutes > 0 ? std::numeric_limits<unsigned>::max() : env_or("MWD_CHAOS_KILLS", 12);
  std::string error;
  const std::vector<Service> victims = services_to_kill(error);
  ASSERT_FALSE(victims.empty()) << error;
  std::cout << "chaos: seed " << seed << ", "
            << (minutes > 0 ? std::to_string(minutes) + " minutes of kills"
                            : std::to_string(kills) + " kills")
            << ", " << tools << " tools, outages 0-" << max_outage_ms << " ms, domain "
            << domain_id_ << std::endl;
  RecordProperty("seed", static_cast<int>(seed));
  const auto started = std::chrono::steady_clock::now();

  // GIVEN the observer, then the whole rig; the acquisition last, once discovery had time
  line_.emplace();
  ASSERT_TRUE(line_->ok());
  write_file("scenario.yaml", scenario(tools));
  // The domain's port files from before: an earlier test that held this domain over shared
  // memory leaves those of its killed participants until reboot; they are not this rig's.
  const auto shm_before = shm_port_files_of_domain(domain_id_);
  const std::string started_observer = observer_.start(domain_id_, loopback_qos());
  ASSERT_EQ(started_observer, "");
  for (Service s : {kRigDepth, kGateway, kRecorder, kSolver}) services_[s] = &start_service(s);
  std::this_thread::sleep_for(1500ms);
  services_[kAcquisition] = &start_service(kAcquisition);
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 100; }, 60s, 200ms))
      << services_[kGateway]->err() << services_[kSolver]->err();

  // WHEN services are killed one at a time at seeded moments, each restarted after 0-3 s:
  // rounds of the services in a seeded order, never the same service twice in a row
  std::mt19937 random(seed);
  std::vector<Service> order;
  const auto victim = [&](unsigned k) {
    while (order.size() <= k) {
      std::vector<Service> round = victims;
      for (std::size_t i = round.size() - 1; i > 0; --i)
        std::swap(round[i], round[random() % (i + 1)]);
      if (round.size() > 1 && !order.empty() && round[0] == order.back()) {
        std::swap(round[0], round[1]);
      }
      order.insert(order.end(), round.begin(), round.end());
    }
    return order[k];
  };
  const auto minutes_of_kills = std::chrono::minutes(minutes);
  const auto kills_started = std::chrono::steady_clock::now();
  const auto go_on = [&](unsigned k) {
    return minutes > 0 ? std::chrono::steady_clock::now() - kills_started < minutes_of_kills
                       : k < kills;
  };
  // What the observer has seen, checked against the log as it grows: pending is what the
  // log does not hold yet.
  LogFollower log(path("log.sqlite"));
  std::size_t observed_cursor = 0;
  std::set<AttitudeKey> pending;
  const auto missing_now = [&] {
    for (auto& key : observer_.attitude_keys_since(observed_cursor)) pending.insert(key);
    log.update();
    for (auto it = pending.begin(); it != pending.end();) {
      it = log.holds(*it) || lost_for_good_.count(*it) != 0 ? pending.erase(it) : std::next(it);
    }
    return pending;
  };
  const char* resources_file = std::getenv("MWD_CHAOS_RESOURCES");  // else in the run's dir
  std::ofstream resources(resources_file != nullptr && *resources_file != '\0'
                              ? std::string(resources_file)
                              : path("resources.csv"));
  resources << "seconds,service,generation,pid,rss_kib,fds\n";
  std::vector<ResourceSample> samples;
  auto next_sample = std::chrono::steady_clock::now();
  const auto sample_resources = [&] {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_sample) return;
    next_sample = now + std::chrono::seconds(sample_s);
    const double seconds = std::chrono::duration<double>(now - kills_started).count();
    std::cout << "soak: " << static_cast<int>(seconds) << " s";
    for (int s = 0; s < kServices; ++s) {
      const auto r = process_resources(services_[s]->pid());
      if (!r) continue;
      samples.push_back({seconds, static_cast<Service>(s), generation_[s], *r});
      resources << seconds << "," << kNames[s] << "," << generation_[s] << ","
                << services_[s]->pid() << "," << r->rss_kib << "," << r->fds << "\n";
      std::cout << ", " << kNames[s] << " " << r->rss_kib / 1024 << " MiB " << r->fds << " fds";
    }
    resources.flush();
    std::cout << "; " << log.rows() << " rows logged" << std::endl;
  };
  int killed[kServices] = {};
  std::vector<int> outages_ms;
  std::uint64_t lines_not_resumed = 0, not_recovered = 0;
  std::vector<std::chrono::steady_clock::time_point> solver_restarts;
  unsigned k = 0;
  for (; go_on(k); ++k) {
    const Service s = victim(k);
    sample_resources();
    std::this_thread::sleep_for(std::chrono::milliseconds(200 + random() % 1800));
    const int outage_ms = static_cast<int>(random() % (max_outage_ms + 1));
    note_shm(s);
    services_[s]->send(SIGKILL);
    ASSERT_EQ(services_[s]->wait_for_exit(10s), 128 + SIGKILL) << kNames[s];
    std::this_thread::sleep_for(std::chrono::milliseconds(outage_ms));
    // What the rig had delivered when the service came back must all reach the log.
    for (auto& key : observer_.attitude_keys_since(observed_cursor)) pending.insert(key);
    const std::set<AttitudeKey> seen = pending;
    const std::uint64_t receipts = observer_.attitude_receipts();
    const std::uint64_t depths = observer_.depth_receipts();
    const std::size_t frames = line_->frames().size();
    ++generation_[s];
    services_[s] = &start_service(s);
    ++killed[s];
    outages_ms.push_back(outage_ms);
    const auto restarted = std::chrono::steady_clock::now();
    if (s == kSolver) solver_restarts.push_back(restarted);
    const auto since_restart_ms = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(
                 std::chrono::steady_clock::now() - restarted)
          .count();
    };
    // Recovered: the restarted service is back at work and the log holds all of `seen`.
    const auto back = [&] {
      switch (s) {
        case kGateway:
          return line_->frames().size() > frames;
        case kRecorder:
          return std::filesystem::exists(recording(generation_[s]));
        case kRigDepth:
          return observer_.depth_receipts() > depths;
        default:
          return observer_.attitude_receipts() > receipts + 100;
      }
    };
    const bool is_back = eventually(back, 60s, 100ms);
    const auto back_ms = since_restart_ms();
    if (!is_back) {
      ADD_FAILURE() << "kill " << k + 1 << ": " << kNames[s] << " not back within 60 s\n"
                    << services_[s]->err();
      if (s == kGateway) ++lines_not_resumed;
    }
    std::set<AttitudeKey> missing;
    const auto caught_up = [&] {
      const std::set<AttitudeKey>& not_logged = missing_now();
      missing.clear();
      std::set_intersection(seen.begin(), seen.end(), not_logged.begin(), not_logged.end(),
                            std::inserter(missing, missing.end()));
      return missing.empty();
    };
    if (!eventually(caught_up, 60s, 500ms)) {
      // Lost: the final check names them; later kills do not wait for them again.
      ++not_recovered;
      lost_for_good_.insert(missing.begin(), missing.end());
    }
    // Figures only (nothing waits on them): when it was back, when the log had caught up.
    std::cout << "chaos: kill " << k + 1 << " " << kNames[s] << ", outage " << outage_ms
              << " ms, back after " << back_ms << " ms, log complete after " << since_restart_ms()
              << " ms" << std::endl;
  }
  const unsigned kills_done = k;
  next_sample = {};
  sample_resources();
  for (int s = 0; s < kServices; ++s) note_shm(static_cast<Service>(s));

  // AND the rig is stopped politely once everything the observer saw is logged
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(services_[kAcquisition]->stop(), 0) << services_[kAcquisition]->err();
  std::this_thread::sleep_for(1s);  // the last solutions reach every reader
  eventually([&] { return missing_now().empty(); }, 60s, 500ms);
  EXPECT_EQ(services_[kGateway]->stop(), 0) << services_[kGateway]->err();
  EXPECT_EQ(services_[kRecorder]->stop(), 0) << services_[kRecorder]->err();
  EXPECT_EQ(services_[kSolver]->stop(), 0) << services_[kSolver]->err();
  EXPECT_EQ(services_[kRigDepth]->stop(), 0) << services_[kRigDepth]->err();
  observer_.stop();
  const auto observed = observer_.attitudes();
  const auto observed_stations = observer_.stations();
  const auto source_times = observer_.source_times();
  const auto station_arrivals = observer_.station_arrivals();

  // THEN every attitude the observer received is in the log store exactly once, as received
  const LoggedAttitudes logged = read_logged(path("log.sqlite"));
  ASSERT_EQ(logged.error, "");
  std::vector<AttitudeKey> lost, twice, differing, unobserved;
  for (const auto& [key, a] : observed) {
    const auto row = logged.first.find(key);
    if (row == logged.first.end()) {
      lost.push_back(key);
    } else if (!same_value(row->second.inclination_deg, a.inclination_deg) ||
               !same_value(row->second.azimuth_magnetic_deg, a.azimuth_magnetic_deg) ||
               row->second.qc != a.qc) {
      differing.push_back(key);
    }
  }
  std::uint64_t rows = 0;
  for (const auto& [key, n] : logged.count) {
    rows += static_cast<std::uint64_t>(n);
    if (n > 1) twice.push_back(key);
    if (observed.count(key) == 0) unobserved.push_back(key);
  }
  EXPECT_GT(observed.size(), 1000u);
  EXPECT_TRUE(lost.empty()) << lost.size()
                            << " observed attitudes not logged:" << describe_keys(lost);
  EXPECT_TRUE(twice.empty()) << twice.size() << " logged twice:" << describe_keys(twice);
  EXPECT_TRUE(differing.empty()) << differing.size()
                                 << " logged with other values:" << describe_keys(differing);
  EXPECT_EQ(not_recovered, 0u) << "kills after which the log did not catch up within 60 s";

  // AND every survey station the observer received is logged once, with its depth
  log_store::LogStoreConfig config;
  config.path = path("log.sqlite");
  config.read_only = true;
  auto store = log_store::LogStore::open(config);
  ASSERT_TRUE(store.ok());
  auto station_rows = store.value()->query_survey_stations({});
  ASSERT_TRUE(station_rows.ok());
  std::map<StationKey, std::vector<messages::SurveyStationMsg>> logged_stations;
  for (const auto& row : *station_rows) logged_stations[key_of(row.station)].push_back(row.station);
  std::size_t stations_lost = 0, stations_twice = 0, depth_differs = 0, with_depth = 0,
              without_depth_after_solver_restart = 0;
  for (const auto& [key, station] : observed_stations) {
    const auto it = logged_stations.find(key);
    if (it == logged_stations.end()) {
      ++stations_lost;
      continue;
    }
    if (it->second.size() > 1) ++stations_twice;
    if (!same_value(it->second[0].measured_depth_m, station.measured_depth_m)) ++depth_differs;
    if (std::isfinite(station.measured_depth_m)) {
      ++with_depth;
    } else {
      // Figures only: whether it came from a solver just restarted (no depth received yet).
      const auto arrived = station_arrivals.at(key);
      for (const auto& restart : solver_restarts) {
        if (arrived >= restart && arrived - restart < 5s) {
          ++without_depth_after_solver_restart;
          break;
        }
      }
    }
  }
  EXPECT_GT(observed_stations.size(), 0u);
  EXPECT_GT(with_depth, 0u);
  EXPECT_EQ(stations_lost, 0u);
  EXPECT_EQ(stations_twice, 0u);
  EXPECT_EQ(depth_differs, 0u);

  // AND each recorder run's file, recovered when it was killed, is valid and holds every
  // message it received up to its last flushed chunk, each one the observer saw too
  std::uint64_t recorded = 0, recorded_unobserved = 0;
  for (int g = 0; g <= generation_[kRecorder]; ++g) {
    std::string file = recording(g);
    const bool killed_run = g < generation_[kRecorder];
    if (killed_run) {
      const std::string out = path("rec-" + std::to_string(g) + ".recovered.mcap");
      const std::string label = "recover-" + std::to_string(g);
      auto& recover = start(label, "mwd-mcap", {"recover", file, out}, false);
      ASSERT_EQ(recover.wait_for_exit(60s), 0) << recover.err();
      file = out;
    }
    const RecordedFile r = read_recording(file);
    ASSERT_TRUE(r.opened) << file << ": " << r.error;
    EXPECT_EQ(r.error, "") << file;
    EXPECT_TRUE(r.has_summary) << file;
    EXPECT_EQ(r.problems, 0u) << file;
    EXPECT_EQ(sequence_gaps(r), "") << file;
    // Not asserted: the last solutions of a killed solver can reach the recorder and not the
    // observer (as they can reach the gateway and not the observer); counted in the figures.
    for (std::int64_t t : r.publish_times)
      recorded_unobserved += source_times.count(t) == 0 ? 1 : 0;
    recorded += r.publish_times.size();
  }

  // AND the serial line resumed after every gateway restart, every frame one of the line
  // tool's attitudes that the gateway logged (what it frames is what it received)
  std::vector<messages::AttitudeMsg> line_attitudes;
  for (const auto& [key, a] : logged.first) {
    if (std::get<0>(key) == "tool-1") line_attitudes.push_back(a);
  }
  const auto frames = line_->frames();
  std::size_t foreign_frames = 0;
  for (const auto& frame : frames)
    foreign_frames += frame_is_an_attitude(frame, line_attitudes) ? 0 : 1;
  const auto line_stats = line_->stats();
  EXPECT_EQ(lines_not_resumed, 0u);
  EXPECT_EQ(foreign_frames, 0u);
  // A kill can cut at most the one frame being written.
  EXPECT_LE(line_stats.rejected_frames, static_cast<std::uint64_t>(killed[kGateway]));
  EXPECT_LE(line_stats.bad_bytes, 7u * static_cast<std::uint64_t>(killed[kGateway]));

  // AND no shared-memory file of the rig is left (over UDP none is ever made); over shared
  // memory only the port files of killed participants, which no participant takes again
  // (docs/RIG.md, "A process killed without warning"), and none of their memory segments
  std::vector<std::string> stale;
  for (const auto& file : shm_port_files_of_domain(domain_id_)) {
    if (std::find(shm_before.begin(), shm_before.end(), file) == shm_before.end()) {
      stale.push_back(file);
    }
  }
  for (const auto& file : shm_seen_) {
    if (std::filesystem::exists(file)) stale.push_back(file);
  }
  std::vector<std::string> stale_segments;
  for (const auto& file : stale) {
    if (file.find("fastrtps_port") == std::string::npos) stale_segments.push_back(file);
  }
  if (profile_uses_shared_memory(loopback_qos())) {
    EXPECT_TRUE(stale_segments.empty())
        << stale_segments.size() << " stale segments, first " << stale_segments.front();
  } else {
    EXPECT_TRUE(stale.empty()) << stale.size() << " stale, first " << stale.front();
  }

  const auto seconds =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - started)
          .count();
  int outage_total = 0, outage_max = 0;
  for (int o : outages_ms) outage_total += o, outage_max = std::max(outage_max, o);
  std::cout << "chaos: seed " << seed << ", " << kills_done << " kills (";
  for (int s = 0; s < kServices; ++s) std::cout << (s ? ", " : "") << kNames[s] << " " << killed[s];
  std::cout << "), outages total " << outage_total << " ms, max " << outage_max << " ms; "
            << observed.size() << " attitudes observed, " << rows << " rows logged, " << lost.size()
            << " lost, " << twice.size() << " duplicated, " << unobserved.size()
            << " logged but not observed" << describe_keys(unobserved, 6) << "; "
            << observed_stations.size() << " stations (" << with_depth
            << " with depth; of those without, " << without_depth_after_solver_restart
            << " within 5 s of a solver restart), " << stations_lost << " lost; " << recorded
            << " messages in " << generation_[kRecorder] + 1 << " recordings ("
            << recorded_unobserved << " not observed); " << frames.size() << " frames, "
            << line_stats.rejected_frames << " rejected, " << line_stats.bad_bytes << " bad bytes; "
            << stale.size() << " stale shm files; " << seconds << " s" << std::endl;

  // AND (a soak) the services that were never killed did not grow after their warm-up: memory
  // within 10 % + 8 MiB of what they held then, descriptors within 4
  for (int s = 0; s < kServices; ++s) {
    if (killed[s] > 0) continue;
    std::vector<const ResourceSample*> own;
    for (const auto& sample : samples) {
      if (sample.service == s) own.push_back(&sample);
    }
    if (own.size() < 2) continue;
    const double warm_up_s = std::max(60.0, own.back()->seconds / 6);
    const ResourceSample* warm = own.back();
    for (const auto* sample : own) {
      if (sample->seconds >= warm_up_s) {
        warm = sample;
        break;
      }
    }
    std::uint64_t peak_kib = 0;
    for (const auto* sample : own) peak_kib = std::max(peak_kib, sample->resources.rss_kib);
    const auto& [at_warm, at_end] = std::pair{warm->resources, own.back()->resources};
    std::cout << "soak: " << kNames[s] << " never killed: after warm-up (" << warm->seconds
              << " s) " << at_warm.rss_kib << " KiB, " << at_warm.fds << " fds; at the end ("
              << own.back()->seconds << " s) " << at_end.rss_kib << " KiB, " << at_end.fds
              << " fds; peak " << peak_kib << " KiB" << std::endl;
    if (minutes >= 10) {
      EXPECT_LE(at_end.rss_kib, at_warm.rss_kib + at_warm.rss_kib / 10 + 8 * 1024) << kNames[s];
      EXPECT_LE(at_end.fds, at_warm.fds + 4) << kNames[s];
    }
  }
}

TEST_F(ChaosTest, gateway_down_longer_than_the_kept_history_leaves_one_gap_per_tool) {
  // GIVEN the rig at 100 Hz (the solver keeps 500 solutions per tool: 5 s) and the observer
  ASSERT_NO_FATAL_FAILURE(start_observed_rig(3, 300));
  // WHEN the gateway is killed and comes back 8 s later
  services_[kGateway]->send(SIGKILL);
  ASSERT_EQ(services_[kGateway]->wait_for_exit(10s), 128 + SIGKILL);
  std::map<std::string, std::uint64_t> committed_at_kill;  // the newest sequence logged
  for (const auto& [key, n] : read_logged(path("log.sqlite")).count) {
    committed_at_kill[std::get<0>(key)] =
        std::max(committed_at_kill[std::get<0>(key)], std::get<1>(key));
  }
  std::this_thread::sleep_for(8s);
  const std::size_t frames = line_->frames().size();
  ++generation_[kGateway];
  services_[kGateway] = &start_service(kGateway);
  ASSERT_TRUE(eventually([&] { return line_->frames().size() > frames; }, 60s, 100ms))
      << services_[kGateway]->err();
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(services_[kAcquisition]->stop(), 0);
  std::this_thread::sleep_for(1s);
  // THEN what it missed is one range per tool, the oldest part of the outage: everything
  // before it and after it is logged once (waited for: the kept history arrives first)
  const auto missing = expect_one_gap_per_tool(3);
  for (const auto& [tool, seqs] : missing) {
    // The gap starts after what was committed before the kill.
    EXPECT_GT(seqs.front(), committed_at_kill[tool]) << tool;
  }
}

TEST_F(ChaosTest, a_solver_killed_while_the_gateway_is_frozen_leaves_nothing_unlogged) {
  // GIVEN the rig at 100 Hz and the observer
  ASSERT_NO_FATAL_FAILURE(start_observed_rig(3, 300));
  // WHEN the gateway is frozen (SIGSTOP) for 3 s, less than the kept history, and the solver is
  // killed then: what it solved in those 3 s reached the observer; the gateway has only what its
  // socket held, and the dead solver can repair nothing (without the journal, its last few
  // solutions of each tool are lost here)
  services_[kGateway]->send(SIGSTOP);
  const std::int64_t frozen_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
  std::this_thread::sleep_for(3s);
  services_[kSolver]->send(SIGKILL);
  ASSERT_EQ(services_[kSolver]->wait_for_exit(10s), 128 + SIGKILL);
  const std::int64_t killed_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
  std::this_thread::sleep_for(500ms);
  // AND the solver comes back on its journal, then the gateway thaws and runs on
  ++generation_[kSolver];
  services_[kSolver] = &start_service(kSolver);
  std::this_thread::sleep_for(1s);
  services_[kGateway]->send(SIGCONT);
  std::this_thread::sleep_for(4s);
  EXPECT_EQ(services_[kAcquisition]->stop(), 0);
  std::this_thread::sleep_for(1s);
  const auto observed = observer_.attitude_keys();
  eventually([&] { return missing_from_log(path("log.sqlite"), observed).empty(); }, 30s, 500ms);
  EXPECT_EQ(services_[kGateway]->stop(), 0) << services_[kGateway]->err();
  EXPECT_EQ(services_[kSolver]->stop(), 0) << services_[kSolver]->err();

  // THEN every attitude the observer received is logged once, those of the freeze included
  const std::set<AttitudeKey> missing = missing_from_log(path("log.sqlite"), observed);
  EXPECT_TRUE(missing.empty()) << missing.size() << " observed attitudes not logged:"
                               << describe_keys(
                                      std::vector<AttitudeKey>(missing.begin(), missing.end()));
  const LoggedAttitudes logged = read_logged(path("log.sqlite"));
  for (const auto& [key, n] : logged.count) EXPECT_EQ(n, 1) << std::get<0>(key);
  std::size_t during_freeze = 0;
  for (const auto& [tool, seq, t] : observed) during_freeze += t >= frozen_ns && t < killed_ns;
  EXPECT_GE(during_freeze, 3u * 150u) << "the freeze did not last: it proves nothing";
  // AND the restarted solver says where they came from
  const std::string err = services_[kSolver]->err();
  const std::size_t at = err.find("solution journal ");
  ASSERT_NE(at, std::string::npos) << err;
  const std::size_t colon = err.find("): ", at);
  ASSERT_NE(colon, std::string::npos) << err;
  const unsigned long recovered = std::stoul(err.substr(colon + 3));
  EXPECT_GE(recovered, during_freeze) << err.substr(at, 200);
  std::cout << during_freeze << " solutions observed during the freeze, " << recovered
            << " read back from the journal, all " << observed.size() << " observed logged"
            << std::endl;
}

TEST_F(ChaosTest, a_gateway_frozen_longer_than_the_kept_history_catches_up_and_reports_its_gaps) {
  // GIVEN the rig with 10 tools at 100 Hz (the solver keeps 500 solutions per tool: 5 s)
  constexpr unsigned kTools = 10;
  ASSERT_NO_FATAL_FAILURE(start_observed_rig(kTools, 2000));
  // WHEN the gateway is frozen for 8 s (SIGSTOP: a process starved by swap or a stuck disk,
  // alive to its peers' sockets but answering nothing), then runs on for 12 s
  services_[kGateway]->send(SIGSTOP);
  std::this_thread::sleep_for(8s);
  services_[kGateway]->send(SIGCONT);
  const std::int64_t thawed_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
  std::this_thread::sleep_for(12s);
  EXPECT_EQ(services_[kAcquisition]->stop(), 0);
  std::this_thread::sleep_for(1s);
  const auto observed = observer_.attitude_keys();
  eventually([&] { return missing_from_log(path("log.sqlite"), observed).size() < 5000; }, 30s,
             500ms);
  std::this_thread::sleep_for(2s);  // the last repairs
  EXPECT_EQ(services_[kGateway]->stop(), 0) << services_[kGateway]->err();
  EXPECT_EQ(services_[kSolver]->stop(), 0);

  // THEN it lost only solutions older than the solver's kept history when it woke, each
  // reported exactly as a gap of the store; it caught up within 4 s of waking and logged
  // everything sampled after that once (a reader that cannot catch up fails here)
  const std::set<AttitudeKey> missing = missing_from_log(path("log.sqlite"), observed);
  std::map<std::string, std::set<std::uint64_t>> missing_by_tool;
  std::size_t after_catch_up = 0;
  for (const auto& [tool, seq, t] : missing) {
    missing_by_tool[tool].insert(seq);
    if (t > thawed_ns + 4'000'000'000) ++after_catch_up;
  }
  EXPECT_EQ(after_catch_up, 0u) << "sampled more than 4 s after the thaw and not logged:"
                                << describe_keys(
                                       std::vector<AttitudeKey>(missing.begin(), missing.end()));
  EXPECT_FALSE(missing.empty()) << "the freeze lost nothing: it proves nothing";
  const LoggedAttitudes logged = read_logged(path("log.sqlite"));
  for (const auto& [key, n] : logged.count) EXPECT_EQ(n, 1) << std::get<0>(key);
  log_store::LogStoreConfig config;
  config.path = path("log.sqlite");
  config.read_only = true;
  auto store = log_store::LogStore::open(config);
  ASSERT_TRUE(store.ok());
  for (unsigned i = 1; i <= kTools; ++i) {
    const std::string tool = "tool-" + std::to_string(i);
    auto gaps = store.value()->sequence_gaps(tool);
    ASSERT_TRUE(gaps.ok()) << gaps.status().message();
    std::set<std::uint64_t> reported;
    for (const auto& g : *gaps) {
      for (std::uint64_t s = g.gap.first; s <= g.gap.last; ++s) reported.insert(s);
    }
    EXPECT_EQ(reported, missing_by_tool[tool]) << tool;
    std::cout << tool << ": " << missing_by_tool[tool].size() << " missing in " << gaps->size()
              << " gaps" << std::endl;
  }
}

}  // namespace
}  // namespace mwd::test
