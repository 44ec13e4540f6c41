#include "mwd/core/survey_detector.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "mwd/core/angles.hpp"
#include "mwd/core/survey_station.hpp"

namespace mwd::core {
namespace {

constexpr std::int64_t kStepNs = 10'000'000;  // 100 Hz
constexpr double kNoiseG = 0.0002;            // a tenth of the default stillness limit
constexpr double kNoiseNanotesla = 10.0;

struct Vectors {
  Eigen::Vector3d gravity_g;
  Eigen::Vector3d field_nT;
};

// Gravity and field in the tool frame (docs/CONVENTIONS.md) for an attitude, built from the tool's
// axes in north-east-down, independently of the solver.
Vectors tool_vectors(double inclination_deg, double azimuth_deg, double toolface_deg,
                     double field_nT = 50000.0, double dip_deg = 60.0) {
  const double inc = deg_to_rad(inclination_deg);
  const double az = deg_to_rad(azimuth_deg);
  const double tf = deg_to_rad(toolface_deg);
  const Eigen::Vector3d z(std::sin(inc) * std::cos(az), std::sin(inc) * std::sin(az),
                          std::cos(inc));  // downhole
  const Eigen::Vector3d high_side(std::cos(inc) * std::cos(az), std::cos(inc) * std::sin(az),
                                  -std::sin(inc));
  const Eigen::Vector3d left = high_side.cross(z);
  const Eigen::Vector3d x = std::cos(tf) * left + std::sin(tf) * high_side;
  const Eigen::Vector3d y = -std::sin(tf) * left + std::cos(tf) * high_side;
  const Eigen::Vector3d gravity_ned(0.0, 0.0, 1.0);
  const Eigen::Vector3d field_ned =
      field_nT * Eigen::Vector3d(std::cos(deg_to_rad(dip_deg)), 0.0, std::sin(deg_to_rad(dip_deg)));
  return {{gravity_ned.dot(x), gravity_ned.dot(y), gravity_ned.dot(z)},
          {field_ned.dot(x), field_ned.dot(y), field_ned.dot(z)}};
}

class StaticSurveyDetectorTest : public ::testing::Test {
 protected:
  // Feeds n noisy readings around v; returns the windows the detector emitted.
  std::vector<StillWindow> feed_still(const Vectors& v, int n) {
    std::vector<StillWindow> windows;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d g = v.gravity_g + kNoiseG * noise();
      const Eigen::Vector3d b = v.field_nT + kNoiseNanotesla * noise();
      fed_.push_back({g, b});
      if (auto w = push(g, b)) windows.push_back(*w);
    }
    return windows;
  }

  std::optional<StillWindow> push(const Eigen::Vector3d& g, const Eigen::Vector3d& b) {
    t_ns_ += kStepNs;
    return detector_.push(t_ns_, g, b);
  }

  Eigen::Vector3d noise() { return {normal_(rng_), normal_(rng_), normal_(rng_)}; }

  StaticSurveyDetector detector_;  // default config: 50 readings, 0.002 g, 150 nT
  std::int64_t t_ns_ = 1'000'000'000;
  std::vector<Vectors> fed_;
  std::mt19937_64 rng_{7};
  std::normal_distribution<double> normal_{0.0, 1.0};
};

TEST_F(StaticSurveyDetectorTest, still_readings_give_exactly_one_window_with_their_means) {
  // GIVEN a tool held still for 300 readings with small noise
  const Vectors station = tool_vectors(30.0, 45.0, 60.0);
  const std::int64_t t_start = t_ns_ + kStepNs;
  // WHEN fed to the detector
  const auto windows = feed_still(station, 300);
  // THEN one window, as soon as the first 50 readings are in, holding their exact mean
  ASSERT_EQ(windows.size(), 1u);
  const StillWindow& w = windows.front();
  EXPECT_EQ(w.sample_count, 50u);
  EXPECT_EQ(w.t_first_ns, t_start);
  EXPECT_EQ(w.t_last_ns, t_start + 49 * kStepNs);
  Eigen::Vector3d mean_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_b = Eigen::Vector3d::Zero();
  for (int i = 0; i < 50; ++i) {
    mean_g += fed_[i].gravity_g / 50.0;
    mean_b += fed_[i].field_nT / 50.0;
  }
  EXPECT_LT((w.mean_gravity_g - mean_g).norm(), 1e-12);
  EXPECT_LT((w.mean_field_nT - mean_b).norm(), 1e-9);
  // and close to the truth: the error is about noise * sqrt(3 / 50), a quarter of the noise
  EXPECT_LT((w.mean_gravity_g - station.gravity_g).norm(), kNoiseG);
  EXPECT_LT((w.mean_field_nT - station.field_nT).norm(), kNoiseNanotesla);
}

TEST_F(StaticSurveyDetectorTest, reports_rms_spreads_of_the_window) {
  // GIVEN readings alternating exactly +d and -d about a mean, in a different axis each
  const Vectors v = tool_vectors(10.0, 200.0, 300.0);
  const Eigen::Vector3d dg(0.0, 0.001, 0.0);
  const Eigen::Vector3d db(30.0, 0.0, 40.0);  // |db| = 50 nT
  std::optional<StillWindow> window;
  for (int i = 0; i < 50; ++i) {
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    window = push(v.gravity_g + sign * dg, v.field_nT + sign * db);
    if (i < 49) {
      EXPECT_FALSE(window.has_value()) << "reading " << i;
    }
  }
  // WHEN the window fills THEN the RMS deviation is exactly |d| and the mean the centre
  ASSERT_TRUE(window.has_value());
  EXPECT_NEAR(window->gravity_spread_g, 0.001, 1e-15);
  EXPECT_NEAR(window->field_spread_nT, 50.0, 1e-9);
  EXPECT_LT((window->mean_gravity_g - v.gravity_g).norm(), 1e-15);
  EXPECT_LT((window->mean_field_nT - v.field_nT).norm(), 1e-9);
}

TEST_F(StaticSurveyDetectorTest, movement_then_stillness_gives_a_second_window) {
  // GIVEN a station, a 20-reading turn (ending short of the second station), another station
  const Vectors first = tool_vectors(30.0, 45.0, 60.0);
  const Vectors second = tool_vectors(32.0, 47.0, 120.0);
  auto windows = feed_still(first, 100);
  for (int i = 0; i < 20; ++i) {
    const double f = i / 20.0;
    const Vectors m = tool_vectors(30.0 + 2.0 * f, 45.0 + 2.0 * f, 60.0 + 60.0 * f);
    EXPECT_FALSE(push(m.gravity_g, m.field_nT).has_value()) << "moving reading " << i;
  }
  const std::int64_t t_second = t_ns_ + kStepNs;
  const auto more = feed_still(second, 100);
  windows.insert(windows.end(), more.begin(), more.end());
  // WHEN all are fed THEN two windows; the second begins at the first reading after the turn
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[1].t_first_ns, t_second);
  EXPECT_LT((windows[1].mean_gravity_g - second.gravity_g).norm(), 4.0 * kNoiseG);
  EXPECT_LT((windows[1].mean_field_nT - second.field_nT).norm(), 4.0 * kNoiseNanotesla);
}

TEST_F(StaticSurveyDetectorTest, one_reading_beyond_the_limits_holds_off_the_window) {
  // GIVEN 30 still readings, one 0.01 g off (a knock), then still again
  const Vectors v = tool_vectors(45.0, 90.0, 0.0);
  EXPECT_TRUE(feed_still(v, 30).empty());
  EXPECT_FALSE(push(v.gravity_g + Eigen::Vector3d(0.01, 0.0, 0.0), v.field_nT).has_value());
  // WHEN more still readings follow THEN no window holds the knock: the first comes after
  // 50 clean readings
  const std::int64_t t_clean = t_ns_ + kStepNs;
  const auto windows = feed_still(v, 100);
  ASSERT_EQ(windows.size(), 1u);
  EXPECT_EQ(windows[0].t_first_ns, t_clean);
}

TEST_F(StaticSurveyDetectorTest, non_finite_reading_resets_the_window) {
  // GIVEN 30 still readings and a NaN
  const Vectors v = tool_vectors(20.0, 10.0, 90.0);
  EXPECT_TRUE(feed_still(v, 30).empty());
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(push(v.gravity_g, nan).has_value());
  // WHEN 49 more still readings follow THEN no window yet (the 30 before the NaN are gone)
  const std::int64_t t_after = t_ns_ + kStepNs;
  EXPECT_TRUE(feed_still(v, 49).empty());
  // AND the 50th after the NaN completes a window that starts after it
  const auto windows = feed_still(v, 1);
  ASSERT_EQ(windows.size(), 1u);
  EXPECT_EQ(windows[0].t_first_ns, t_after);
  EXPECT_EQ(windows[0].sample_count, 50u);
}

TEST_F(StaticSurveyDetectorTest, dropout_during_a_still_period_gives_no_second_window) {
  // GIVEN a reported station WHEN a NaN interrupts it and the tool stays where it was
  const Vectors v = tool_vectors(20.0, 10.0, 90.0);
  EXPECT_EQ(feed_still(v, 60).size(), 1u);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(push(Eigen::Vector3d(inf, 0.0, 0.0), v.field_nT).has_value());
  // THEN the same still period gives no second station
  EXPECT_TRUE(feed_still(v, 200).empty());
}

TEST_F(StaticSurveyDetectorTest, move_hidden_by_a_dropout_gives_a_second_window) {
  // GIVEN a reported station, a dropout, and the tool still somewhere else after it
  EXPECT_EQ(feed_still(tool_vectors(20.0, 10.0, 90.0), 60).size(), 1u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(push(Eigen::Vector3d(nan, nan, nan), Eigen::Vector3d::Zero()).has_value());
  // WHEN still readings follow THEN a new station: its mean differs from the last one's
  EXPECT_EQ(feed_still(tool_vectors(25.0, 10.0, 90.0), 60).size(), 1u);
}

TEST_F(StaticSurveyDetectorTest, reset_rearms_the_detector) {
  // GIVEN a reported station WHEN reset and still again THEN a second window
  const Vectors v = tool_vectors(5.0, 300.0, 30.0);
  EXPECT_EQ(feed_still(v, 60).size(), 1u);
  detector_.reset();
  EXPECT_TRUE(feed_still(v, 49).empty());
  EXPECT_EQ(feed_still(v, 1).size(), 1u);
}

TEST_F(StaticSurveyDetectorTest, honours_window_length_from_config) {
  // GIVEN a 10-reading window WHEN still readings arrive THEN the 10th completes it
  detector_ = StaticSurveyDetector(StillnessConfig{10, 0.002, 150.0});
  const Vectors v = tool_vectors(60.0, 120.0, 240.0);
  EXPECT_TRUE(feed_still(v, 9).empty());
  const auto windows = feed_still(v, 1);
  ASSERT_EQ(windows.size(), 1u);
  EXPECT_EQ(windows[0].sample_count, 10u);
}

// ---- survey station ----

// Stations from windows the detector found share its helpers.
class SurveyStationTest : public StaticSurveyDetectorTest {};

TEST_F(SurveyStationTest, solves_the_mean_reading) {
  // GIVEN a still window at inclination 30, azimuth 45, toolface 60 with known spreads
  const Vectors v = tool_vectors(30.0, 45.0, 60.0);
  StillWindow window;
  window.t_first_ns = 100;
  window.t_last_ns = 590;
  window.sample_count = 50;
  window.mean_gravity_g = v.gravity_g;
  window.mean_field_nT = v.field_nT;
  window.gravity_spread_g = 0.001;
  window.field_spread_nT = 50.0;
  // WHEN made into a station
  const SurveyStation station = make_survey_station(window, SolverConfig{});
  // THEN it carries the attitude of the mean reading and the window's bookkeeping
  ASSERT_TRUE(station.attitude.inclination_deg.has_value());
  ASSERT_TRUE(station.attitude.azimuth_magnetic_deg.has_value());
  ASSERT_TRUE(station.attitude.toolface_deg.has_value());
  EXPECT_NEAR(*station.attitude.inclination_deg, 30.0, 1e-9);
  EXPECT_NEAR(*station.attitude.azimuth_magnetic_deg, 45.0, 1e-9);
  EXPECT_NEAR(*station.attitude.toolface_deg, 60.0, 1e-9);
  EXPECT_EQ(station.attitude.toolface_kind, ToolfaceKind::kGravity);
  EXPECT_EQ(station.t_first_ns, 100);
  EXPECT_EQ(station.t_last_ns, 590);
  EXPECT_EQ(station.sample_count, 50u);
  EXPECT_EQ(station.gravity_spread_g, 0.001);
  EXPECT_EQ(station.field_spread_nT, 50.0);
  // AND the angular spreads follow the documented estimate
  const double tilt = 0.001;  // rad, |G| = 1
  const double b_h = 50000.0 * std::cos(deg_to_rad(60.0));
  const double b_v = 50000.0 * std::sin(deg_to_rad(60.0));
  const double sin_inc = std::sin(deg_to_rad(30.0));
  ASSERT_TRUE(station.inclination_spread_deg.has_value());
  ASSERT_TRUE(station.azimuth_spread_deg.has_value());
  ASSERT_TRUE(station.toolface_spread_deg.has_value());
  EXPECT_NEAR(*station.inclination_spread_deg, rad_to_deg(tilt), 1e-9);
  const double az_rad = std::sqrt(
      std::pow(50.0 / b_h, 2) + tilt * tilt * (1.0 / (sin_inc * sin_inc) + std::pow(b_v / b_h, 2)));
  EXPECT_NEAR(*station.azimuth_spread_deg, rad_to_deg(az_rad), 1e-9);
  EXPECT_NEAR(*station.toolface_spread_deg, rad_to_deg(tilt / sin_inc), 1e-9);
}

TEST_F(SurveyStationTest, detected_window_matches_the_attitude_within_its_spreads) {
  // GIVEN noisy still readings at inclination 60, azimuth 250, toolface 200
  const auto windows = feed_still(tool_vectors(60.0, 250.0, 200.0), 60);
  ASSERT_EQ(windows.size(), 1u);
  // WHEN made into a station THEN the angles are within their estimated spreads
  const SurveyStation station = make_survey_station(windows[0], SolverConfig{});
  ASSERT_TRUE(station.attitude.inclination_deg && station.attitude.azimuth_magnetic_deg &&
              station.attitude.toolface_deg);
  ASSERT_TRUE(station.inclination_spread_deg && station.azimuth_spread_deg &&
              station.toolface_spread_deg);
  EXPECT_NEAR(*station.attitude.inclination_deg, 60.0, *station.inclination_spread_deg);
  EXPECT_NEAR(angle_difference_deg(*station.attitude.azimuth_magnetic_deg, 250.0), 0.0,
              *station.azimuth_spread_deg);
  EXPECT_NEAR(angle_difference_deg(*station.attitude.toolface_deg, 200.0), 0.0,
              *station.toolface_spread_deg);
  // and the spreads are those of 0.0002 g and 10 nT per-axis noise: a few hundredths of a degree
  EXPECT_GT(*station.inclination_spread_deg, 0.005);
  EXPECT_LT(*station.inclination_spread_deg, 0.05);
}

}  // namespace
}  // namespace mwd::core
