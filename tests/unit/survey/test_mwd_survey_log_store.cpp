// mwd-survey on the rig's log store, as a real process on a real SQLite file: the stations of a
// tool as CSV, their trajectory, a bad survey excluded (never deleted) and a depth entered by
// hand, each edit in the trail.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "mwd/common/csv.hpp"
#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/test/process.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd {
namespace {

test::ProcessResult survey(const std::vector<std::string>& args) {
  std::vector<std::string> argv{MWD_SURVEY_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::run_process(argv, "");
}

// The rows of a CSV text as maps column -> cell.
std::vector<std::map<std::string, std::string>> rows_of(const std::string& text) {
  std::istringstream in(text);
  common::CsvReader reader(in);
  std::vector<std::map<std::string, std::string>> rows;
  const auto header = reader.next();
  if (!header) return rows;
  while (auto record = reader.next()) {
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header->fields.size() && i < record->fields.size(); ++i) {
      row[header->fields[i]] = record->fields[i];
    }
    rows.push_back(row);
  }
  return rows;
}

class SurveyLogStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("log.sqlite");
    log_store::LogStoreConfig config;
    config.path = path_;
    auto store = log_store::LogStore::open(config);
    ASSERT_TRUE(store.ok()) << store.status().message();
    // A vertical start, a build to 10 deg toward 45 deg true, a bad survey, one without depth.
    const double md[] = {100.0, 130.0, 160.0, std::nan("")};
    const double inc[] = {0.0, 10.0, 55.0, 11.0};
    for (int i = 0; i < 4; ++i) {
      messages::SurveyStationMsg s;
      s.tool_id = "tool-1";
      s.t_first_ns = 1000 * (i + 1);
      s.t_last_ns = 1000 * (i + 1) + 500;
      s.attitude.tool_id = "tool-1";
      s.attitude.inclination_deg = inc[i];
      s.attitude.azimuth_magnetic_deg = 41.0;
      s.attitude.azimuth_true_deg = 45.0;
      s.measured_depth_m = md[i];
      ASSERT_TRUE(store.value()->append_survey_station(s).ok());
    }
  }

  test::TempDir dir_{"mwd-survey"};
  std::string path_;
};

TEST_F(SurveyLogStoreTest, lists_the_stations_with_a_depth_as_trajectory_input) {
  const auto listed = survey({"stations", "--log-store", path_, "--tool", "tool-1"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  const auto rows = rows_of(listed.out);
  ASSERT_EQ(rows.size(), 3u);  // the one without a depth is left out
  EXPECT_EQ(rows[1].at("md"), "130.000000");
  EXPECT_EQ(rows[1].at("azi"), "45.000000");
  EXPECT_EQ(rows[1].at("azi_north"), "true");
  EXPECT_EQ(rows[1].at("depth_source"), "rig");
  const auto all = survey({"stations", "--log-store", path_, "--all"});
  EXPECT_EQ(rows_of(all.out).size(), 4u);
}

TEST_F(SurveyLogStoreTest, an_excluded_survey_leaves_the_trajectory_but_stays_in_the_store) {
  // GIVEN the trajectory with every station
  const auto before = survey({"trajectory", "--log-store", path_, "--units", "m"});
  ASSERT_EQ(before.exit_code, 0) << before.err;
  ASSERT_EQ(rows_of(before.out).size(), 3u);
  const std::string bad_id = rows_of(before.out)[2].at("id");
  // WHEN the 55 deg survey is excluded
  const auto excluded = survey(
      {"exclude", "--log-store", path_, "--station", bad_id, "--reason", "magnetic interference"});
  ASSERT_EQ(excluded.exit_code, 0) << excluded.err;
  // THEN the trajectory has two stations, the second 30 m of a 0 -> 10 deg build
  const auto after = survey({"trajectory", "--log-store", path_, "--units", "m"});
  ASSERT_EQ(after.exit_code, 0) << after.err;
  const auto rows = rows_of(after.out);
  ASSERT_EQ(rows.size(), 2u);
  const double r = M_PI / 180.0, beta = 10.0 * r, rf = 2.0 / beta * std::tan(beta / 2.0);
  EXPECT_NEAR(std::stod(rows[1].at("tvd")), 15.0 * (1.0 + std::cos(beta)) * rf, 1e-6);
  EXPECT_NEAR(std::stod(rows[1].at("north")), 15.0 * std::sin(beta) * rf * std::cos(45 * r), 1e-6);
  EXPECT_NEAR(std::stod(rows[1].at("dls")), 10.0, 1e-6);  // 10 deg over 30 m
  // AND the store still holds it, marked, with the reason, and the edit is in the trail
  const auto all = rows_of(survey({"stations", "--log-store", path_, "--all"}).out);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[2].at("excluded"), "1");
  EXPECT_EQ(all[2].at("exclude_reason"), "magnetic interference");
  const auto edits = rows_of(survey({"edits", "--log-store", path_}).out);
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].at("what"), "exclude");
  EXPECT_EQ(edits[0].at("reason"), "magnetic interference");
}

TEST_F(SurveyLogStoreTest, a_depth_entered_by_hand_puts_a_station_into_the_trajectory) {
  const auto all = rows_of(survey({"stations", "--log-store", path_, "--all"}).out);
  const std::string no_depth_id = all[3].at("id");
  const auto set = survey({"set-depth", "--log-store", path_, "--station", no_depth_id, "--md",
                           "190", "--reason", "from the tally"});
  ASSERT_EQ(set.exit_code, 0) << set.err;
  const auto rows = rows_of(survey({"stations", "--log-store", path_}).out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[3].at("md"), "190.000000");
  EXPECT_EQ(rows[3].at("depth_source"), "manual");
}

TEST_F(SurveyLogStoreTest, uncertainty_reads_the_stations_of_the_store) {
  // GIVEN the stations with a depth, once from the store and once typed in (true azimuths)
  const std::vector<std::string> flags{
      "uncertainty", "--units",           "m",  "--btotal-nt", "50000",      "--dip-deg",
      "72",          "--declination-deg", "-4", "--model",     "MWD Rev5.10"};
  std::vector<std::string> from_store = flags;
  from_store.insert(from_store.end(), {"--log-store", path_});
  const auto stored = survey(from_store);
  const auto typed = test::run_process(
      [&] {
        std::vector<std::string> argv{MWD_SURVEY_BIN};
        argv.insert(argv.end(), flags.begin(), flags.end());
        return argv;
      }(),
      "md,inc,azi\n100,0,45\n130,10,45\n160,55,45\n");
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  ASSERT_EQ(typed.exit_code, 0) << typed.err;
  // THEN both give the same covariance at each station, none at the first (the tie-on)
  const auto a = rows_of(stored.out), b = rows_of(typed.out);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(a[0].at("ee"), "0.000000");
  for (std::size_t r = 0; r < 3; ++r) {
    for (const char* c : {"nn", "ee", "vv", "ne", "nv", "ev", "semi_major_m"}) {
      EXPECT_EQ(a[r].at(c), b[r].at(c)) << r << " " << c;
    }
    EXPECT_EQ(a[r].at("status"), "ok");
  }
  EXPECT_NE(a[2].at("ee"), "0.000000");
}

TEST_F(SurveyLogStoreTest, msa_reads_the_stations_attitudes_and_measured_field) {
  // GIVEN a store holding 30 stations of a tool with 800 nT axial interference, as the solver
  // logs them (attitude, total field and dip; magnetic azimuth)
  const std::string path = dir_.file("msa.sqlite");
  log_store::LogStoreConfig config;
  config.path = path;
  auto store = log_store::LogStore::open(config);
  ASSERT_TRUE(store.ok()) << store.status().message();
  core::SensorErrorModel errors;
  errors.mag_noise_nT = 20.0;
  errors.hard_iron_nT = Eigen::Vector3d(0.0, 0.0, 800.0);
  core::SensorSimulator simulator({50000.0, 60.0, 1.0}, errors);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> inc(20.0, 80.0), angle(0.0, 360.0);
  std::vector<double> truth;
  for (int i = 0; i < 30; ++i) {
    const core::TrueAttitude attitude{inc(rng), angle(rng), angle(rng)};
    truth.push_back(attitude.azimuth_magnetic_deg);
    const auto sample = simulator.sample(attitude);
    core::SensorReading reading;
    reading.gravity_g = sample.gravity_g;
    reading.field_nT = sample.field_nT;
    const auto solved = core::solve_attitude(reading, core::SolverConfig{});
    messages::SurveyStationMsg s;
    s.tool_id = s.attitude.tool_id = "tool-2";
    s.t_first_ns = 1000 * (i + 1);
    s.t_last_ns = 1000 * (i + 1) + 500;
    s.attitude.inclination_deg = *solved.inclination_deg;
    s.attitude.azimuth_magnetic_deg = *solved.azimuth_magnetic_deg;
    s.attitude.gravity_toolface_deg = *solved.gravity_toolface_deg;
    s.attitude.total_field_nT = *solved.total_field_nT;
    s.attitude.dip_deg = *solved.dip_deg;
    s.measured_depth_m = 100.0 * (i + 1);
    ASSERT_TRUE(store.value()->append_survey_station(s).ok());
  }
  store.value().reset();
  // WHEN msa runs on the store
  const auto result = survey({"msa", "--log-store", path, "--tool", "tool-2", "--btotal-nt",
                              "50000", "--dip-deg", "60", "--bias-only"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // THEN every station's corrected azimuth is within 0.2 deg of the truth, the raw one beside it
  const auto rows = rows_of(result.out);
  ASSERT_EQ(rows.size(), 30u);
  double raw_max = 0.0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].at("azi_north"), "magnetic");
    EXPECT_NEAR(std::remainder(std::stod(rows[r].at("azi_msa_deg")) - truth[r], 360.0), 0.0, 0.2)
        << r;
    raw_max = std::max(
        raw_max, std::abs(std::remainder(std::stod(rows[r].at("azi_raw_deg")) - truth[r], 360.0)));
  }
  EXPECT_GT(raw_max, 1.0);
  EXPECT_NE(result.err.find("axial_bias_nT"), std::string::npos) << result.err;
}

TEST_F(SurveyLogStoreTest, refuses_an_unknown_station_a_missing_reason_and_a_missing_store) {
  const auto unknown =
      survey({"exclude", "--log-store", path_, "--station", "999", "--reason", "x"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no survey station 999"), std::string::npos) << unknown.err;
  EXPECT_NE(survey({"exclude", "--log-store", path_, "--station", "1"}).exit_code, 0);
  const auto missing = survey({"stations", "--log-store", dir_.file("nowhere.sqlite")});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_FALSE(missing.err.empty());
}

}  // namespace
}  // namespace mwd
