// The paper's models (eq. 4, eq. 14, eq. 15/16), its corrected derivation and the earlier
// eq. 3 model, measured against the forward model: their errors are facts to pin, not bugs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "attitude_test_support.hpp"
#include "mwd/core/angles.hpp"
#include "mwd/core/attitude_solver.hpp"

namespace mwd::core {
namespace {

using test::grid_circle_deg;
using test::inclinometer_reading;

class PaperModelsTest : public ::testing::Test {
 protected:
  AttitudeSolution solve(AttitudeModel model, const TrueAttitude& truth, double dip_deg = 45.0) {
    SolverConfig config;
    config.model = model;
    return solve_attitude(inclinometer_reading(truth, {50000.0, dip_deg, 1.0}), config);
  }

  // Largest azimuth error over every azimuth and toolface at one inclination.
  double max_azimuth_error_deg(AttitudeModel model, double inc, double dip_deg) {
    double worst = 0.0;
    for (double az : grid_circle_deg()) {
      for (double tf : grid_circle_deg()) {
        const AttitudeSolution s = solve(model, {inc, az, tf}, dip_deg);
        EXPECT_TRUE(s.azimuth_magnetic_deg);
        if (s.azimuth_magnetic_deg) {
          worst = std::max(worst, std::abs(angle_difference_deg(*s.azimuth_magnetic_deg, az)));
        }
      }
    }
    return worst;
  }
};

TEST_F(PaperModelsTest, eq4_inclination_always_reads_low) {
  // GIVEN alpha_x = alpha_y = 30 deg: sin I = sqrt(sin^2 30 + sin^2 30), I = 45 exactly
  SensorReading r;
  r.inclinometer = InclinometerAngles{30.0, 30.0};
  r.field_nT = {20000.0, 0.0, 40000.0};
  SolverConfig config;
  config.model = AttitudeModel::kPaper;
  EXPECT_NEAR(*solve_attitude(r, config).inclination_deg, std::sqrt(1800.0), 1e-9);  // 42.43
  config.model = AttitudeModel::kExact;
  EXPECT_NEAR(*solve_attitude(r, config).inclination_deg, 45.0, 1e-9);
  // AND over the grid eq. 4 is never above the truth
  for (double inc = 1.0; inc < 90.0; inc += 1.0) {
    for (double tf : grid_circle_deg()) {
      const double paper = *solve(AttitudeModel::kPaper, {inc, 0.0, tf}).inclination_deg;
      EXPECT_LE(paper, inc + 1e-9) << inc << " " << tf;
    }
  }
}

TEST_F(PaperModelsTest, eq14_is_second_order_accurate) {
  // Figures of the paper models' analysis (docs/CONVENTIONS.md), dip 45 deg, worst over azimuth
  // and toolface.
  EXPECT_NEAR(max_azimuth_error_deg(AttitudeModel::kPaper, 5.0, 45.0), 0.117, 0.005);
  EXPECT_NEAR(max_azimuth_error_deg(AttitudeModel::kPaper, 30.0, 45.0), 5.01, 0.05);
  // Second order: a tenth of the inclination gives about a hundredth of the error.
  EXPECT_LT(max_azimuth_error_deg(AttitudeModel::kPaper, 0.5, 45.0), 0.0015);
}

TEST_F(PaperModelsTest, eq3_azimuth_sweeps_the_full_circle_when_the_tool_spins) {
  // GIVEN fixed inclination and azimuth, the tool spun about its axis (the paper's test)
  double min_az = 360.0, max_az = 0.0;
  for (double tf = 0.0; tf < 360.0; tf += 10.0) {
    const AttitudeSolution s = solve(AttitudeModel::kEq3, {30.0, 60.0, tf});
    min_az = std::min(min_az, *s.azimuth_magnetic_deg);
    max_az = std::max(max_az, *s.azimuth_magnetic_deg);
  }
  // THEN eq. 3's azimuth takes values all round the circle
  EXPECT_LT(min_az, 20.0);
  EXPECT_GT(max_az, 340.0);
  // AND eq. 14 stays within a few degrees of the truth over the same spin
  EXPECT_LT(max_azimuth_error_deg(AttitudeModel::kPaper, 30.0, 45.0), 5.1);
}

TEST_F(PaperModelsTest, corrected_derivation_is_exact_above_and_below_horizontal) {
  for (double inc : {0.5, 5.0, 30.0, 60.0, 89.0}) {
    EXPECT_LT(max_azimuth_error_deg(AttitudeModel::kPaperCorrected, inc, 60.0), 1e-6) << inc;
  }
}

TEST_F(PaperModelsTest, eq15_gravity_toolface_matches_the_high_side_reference) {
  // eq. 15 uses the angles where the exact model uses their sines: equal on the axes.
  for (double tf : {0.0, 90.0, 180.0, 270.0}) {
    const AttitudeSolution s = solve(AttitudeModel::kPaper, {20.0, 10.0, tf});
    EXPECT_NEAR(angle_difference_deg(*s.gravity_toolface_deg, tf), 0.0, 1e-6) << tf;
  }
  const AttitudeSolution s = solve(AttitudeModel::kPaper, {20.0, 10.0, 45.0});
  EXPECT_NEAR(*s.gravity_toolface_deg, 45.0, 1e-6);  // symmetric case
}

TEST_F(PaperModelsTest, eq16_magnetic_toolface_is_used_below_two_degrees) {
  const AttitudeSolution s = solve(AttitudeModel::kPaper, {1.0, 100.0, 40.0});
  EXPECT_EQ(s.toolface_kind, ToolfaceKind::kMagnetic);
  // atan2(Bx, By) equals GTF + Az only at vertical: within a degree at 1 deg inclination.
  EXPECT_NEAR(angle_difference_deg(*s.toolface_deg, 140.0), 0.0, 1.0);
}

TEST_F(PaperModelsTest, model_names_parse_and_print) {
  for (AttitudeModel m : {AttitudeModel::kExact, AttitudeModel::kPaper,
                          AttitudeModel::kPaperCorrected, AttitudeModel::kEq3}) {
    const auto parsed = parse_attitude_model(to_string(m));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, m);
  }
  EXPECT_EQ(parse_attitude_model("best").status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mwd::core
