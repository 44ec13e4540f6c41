// The exact vector model against the independent forward model over whole grids of
// attitudes, against the public ISCWSA-convention reference vectors, and its QC.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "attitude_test_support.hpp"
#include "mwd/core/angles.hpp"
#include "mwd/core/attitude_solver.hpp"

namespace mwd::core {
namespace {

using test::accelerometer_reading;
using test::grid_circle_deg;
using test::grid_inclinations_deg;
using test::inclinometer_reading;

constexpr double kTightDeg = 1e-7;

void expect_angle_near(const std::optional<double>& got, double want, double tol,
                       const std::string& what) {
  ASSERT_TRUE(got.has_value()) << what << ": undefined, expected " << want;
  EXPECT_NEAR(angle_difference_deg(*got, want), 0.0, tol) << what << ": got " << *got;
  EXPECT_GE(*got, 0.0) << what;
  EXPECT_LT(*got, 360.0) << what;
}

class ExactModelTest : public ::testing::Test {
 protected:
  EarthField earth_{50000.0, 60.0, 1.0};
  SolverConfig config_;
};

TEST_F(ExactModelTest, recovers_every_attitude_of_the_grid_from_accelerometer_vectors) {
  config_.hemisphere = Hemisphere::kUpper;
  int checked = 0;
  for (double inc : grid_inclinations_deg()) {
    for (double az : grid_circle_deg()) {
      for (double tf : grid_circle_deg()) {
        const TrueAttitude truth{inc, az, tf};
        const AttitudeSolution s = solve_attitude(accelerometer_reading(truth, earth_), config_);
        const std::string where = "inc " + std::to_string(inc) + " az " + std::to_string(az) +
                                  " tf " + std::to_string(tf);
        ASSERT_TRUE(s.inclination_deg) << where;
        EXPECT_NEAR(*s.inclination_deg, inc, kTightDeg) << where;
        if (inc == 0.0 || inc == 180.0) {
          EXPECT_FALSE(s.azimuth_magnetic_deg) << where;
          EXPECT_FALSE(s.gravity_toolface_deg) << where;
          EXPECT_TRUE(s.qc & kQcAzimuthUndefined) << where;
          EXPECT_TRUE(s.qc & kQcGravityToolfaceUndefined) << where;
          if (inc == 0.0) expect_angle_near(s.magnetic_toolface_deg, az + tf, kTightDeg, where);
        } else {
          // Azimuth error grows as 1/sin(I) near vertical; the double-precision vectors still
          // hold it to 1e-7 deg at 0.5 deg inclination.
          expect_angle_near(s.azimuth_magnetic_deg, az, kTightDeg, where + " az");
          expect_angle_near(s.gravity_toolface_deg, tf, kTightDeg, where + " gtf");
          expect_angle_near(s.magnetic_toolface_deg, az + tf, kTightDeg, where + " mtf");
        }
        EXPECT_NEAR(*s.dip_deg, 60.0, 1e-9) << where;
        EXPECT_NEAR(*s.total_field_nT, 50000.0, 1e-6) << where;
        EXPECT_NEAR(*s.total_gravity_g, 1.0, 1e-12) << where;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 30000);
}

TEST_F(ExactModelTest, recovers_the_grid_from_a_dual_axis_inclinometer_in_either_hemisphere) {
  for (double inc : grid_inclinations_deg()) {
    config_.hemisphere = inc > 90.0 ? Hemisphere::kLower : Hemisphere::kUpper;
    for (double az : grid_circle_deg()) {
      for (double tf : {0.0, 33.0, 90.0, 200.0, 359.9}) {
        const AttitudeSolution s =
            solve_attitude(inclinometer_reading({inc, az, tf}, earth_), config_);
        ASSERT_TRUE(s.inclination_deg);
        // asin() of a sine near 90 deg loses half the digits: 1e-6 deg there.
        EXPECT_NEAR(*s.inclination_deg, inc, 2e-6) << inc << " " << az << " " << tf;
        if (inc > 0.0 && inc < 180.0) {
          expect_angle_near(s.azimuth_magnetic_deg, az, 2e-5, "az");
          expect_angle_near(s.gravity_toolface_deg, tf, 2e-5, "gtf");
        }
      }
    }
  }
}

TEST_F(ExactModelTest, picks_the_hemisphere_from_the_reference_dip) {
  // GIVEN a dual-axis inclinometer, which cannot see whether I is above or below 90 deg
  config_.hemisphere = Hemisphere::kFromDip;
  config_.reference.dip_deg = 60.0;
  for (double inc : {10.0, 60.0, 85.0, 95.0, 120.0, 170.0}) {
    for (double az : {45.0, 135.0, 300.0}) {
      // WHEN the field agrees with one sign of Gz only
      const AttitudeSolution s =
          solve_attitude(inclinometer_reading({inc, az, 30.0}, earth_), config_);
      // THEN that sign is chosen and the attitude is right
      ASSERT_TRUE(s.inclination_deg);
      EXPECT_NEAR(*s.inclination_deg, inc, 1e-6) << inc << " " << az;
      expect_angle_near(s.azimuth_magnetic_deg, az, 1e-5, "az");
      EXPECT_FALSE(s.qc & kQcHemisphereAmbiguous) << inc << " " << az;
      EXPECT_FALSE(s.qc & kQcDipOutOfTolerance);
    }
  }
}

TEST_F(ExactModelTest, flags_the_hemisphere_ambiguous_when_the_axis_is_across_the_field) {
  // GIVEN a tool at 120 deg heading north in a 60 deg dip field: its axis is perpendicular
  // to the field (Bz = 0), so both signs of Gz give the same dip
  config_.hemisphere = Hemisphere::kFromDip;
  config_.reference.dip_deg = 60.0;
  const AttitudeSolution s =
      solve_attitude(inclinometer_reading({120.0, 0.0, 30.0}, earth_), config_);
  // THEN the solver says it could not tell, rather than guessing silently
  EXPECT_TRUE(s.qc & kQcHemisphereAmbiguous);
}

TEST_F(ExactModelTest, flags_a_wrong_hemisphere_through_the_dip_check) {
  // GIVEN a tool at 120 deg but configured for the upper hemisphere
  config_.hemisphere = Hemisphere::kUpper;
  config_.reference.dip_deg = 60.0;
  const AttitudeSolution s =
      solve_attitude(inclinometer_reading({120.0, 45.0, 30.0}, earth_), config_);
  // THEN the reading is 60 deg and the dip QC says the magnetic answer does not fit
  EXPECT_NEAR(*s.inclination_deg, 60.0, 1e-6);
  EXPECT_TRUE(s.qc & kQcDipOutOfTolerance);
}

TEST_F(ExactModelTest, hemisphere_from_dip_without_a_reference_is_flagged_ambiguous) {
  config_.hemisphere = Hemisphere::kFromDip;
  const AttitudeSolution s =
      solve_attitude(inclinometer_reading({30.0, 45.0, 30.0}, earth_), config_);
  EXPECT_TRUE(s.qc & kQcHemisphereAmbiguous);
  EXPECT_NEAR(*s.inclination_deg, 30.0, 1e-6);  // upper is the fallback
}

TEST_F(ExactModelTest, matches_the_public_iscwsa_convention_vectors) {
  std::ifstream file(std::string(MWD_REFS_DIR) + "/attitude_vectors_iscwsa_convention_DERIVED.csv");
  ASSERT_TRUE(file) << "reference data missing: " << MWD_REFS_DIR;
  std::string line;
  std::getline(file, line);  // header
  int rows = 0;
  while (std::getline(file, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    for (int column = 0; column < 14 && std::getline(ss, cell, ','); ++column) {
      v.push_back(std::stod(cell));
    }
    ASSERT_EQ(v.size(), 14u) << line;
    const double inc = v[1], az = v[2], gtf = v[3], mtf = v[4];
    SensorReading r;
    r.gravity_g = Eigen::Vector3d{v[5], v[6], v[7]};
    r.field_nT = {v[8], v[9], v[10]};
    const AttitudeSolution s = solve_attitude(r, config_);
    const std::string where = "case " + std::to_string(static_cast<int>(v[0]));
    EXPECT_NEAR(*s.inclination_deg, inc, 1e-4) << where;
    EXPECT_NEAR(*s.total_gravity_g, v[11], 1e-6) << where;
    EXPECT_NEAR(*s.total_field_nT, v[12], 1e-2) << where;
    EXPECT_NEAR(*s.dip_deg, v[13], 1e-4) << where;
    if (inc == 0.0) {
      // The vertical case: azimuth and GTF undefined, and flagged.
      EXPECT_FALSE(s.azimuth_magnetic_deg) << where;
      EXPECT_FALSE(s.gravity_toolface_deg) << where;
      EXPECT_TRUE(s.qc & kQcAzimuthUndefined) << where;
    } else {
      expect_angle_near(s.azimuth_magnetic_deg, az, 1e-4, where + " az");
      expect_angle_near(s.gravity_toolface_deg, gtf, 1e-4, where + " gtf");
    }
    expect_angle_near(s.magnetic_toolface_deg, mtf, 1e-4, where + " mtf");
    ++rows;
  }
  EXPECT_EQ(rows, 14);
}

TEST_F(ExactModelTest, reports_true_and_grid_azimuth) {
  config_.reference.declination_deg = -4.0;  // ISCWSA well #1: AzMag - AzTrue = +4
  config_.reference.grid_convergence_deg = 1.5;
  const AttitudeSolution s =
      solve_attitude(accelerometer_reading({30.0, 2.0, 0.0}, earth_), config_);
  expect_angle_near(s.azimuth_magnetic_deg, 2.0, kTightDeg, "mag");
  expect_angle_near(s.azimuth_true_deg, 358.0, kTightDeg, "true");
  expect_angle_near(s.azimuth_grid_deg, 356.5, kTightDeg, "grid");
}

TEST_F(ExactModelTest, chooses_magnetic_toolface_below_the_switch_inclination) {
  for (const auto& [inc, kind] : {std::pair{0.0, ToolfaceKind::kMagnetic},
                                  {0.5, ToolfaceKind::kMagnetic},
                                  {1.9, ToolfaceKind::kMagnetic},
                                  {2.1, ToolfaceKind::kGravity},
                                  {45.0, ToolfaceKind::kGravity}}) {
    const AttitudeSolution s =
        solve_attitude(accelerometer_reading({inc, 100.0, 40.0}, earth_), config_);
    EXPECT_EQ(s.toolface_kind, kind) << inc;
    ASSERT_TRUE(s.toolface_deg) << inc;
    EXPECT_NEAR(*s.toolface_deg, kind == ToolfaceKind::kMagnetic ? 140.0 : 40.0, 1e-7) << inc;
  }
}

class ExactModelQcTest : public ExactModelTest {};

TEST_F(ExactModelQcTest, never_reports_an_angle_from_non_finite_input) {
  for (int which = 0; which < 5; ++which) {
    SensorReading r = inclinometer_reading({30.0, 45.0, 10.0}, earth_);
    const double bad = which % 2 ? std::nan("") : INFINITY;
    if (which == 0) r.inclinometer->alpha_x_deg = bad;
    if (which == 1) r.inclinometer->alpha_y_deg = bad;
    if (which >= 2) r.field_nT[which - 2] = bad;
    const AttitudeSolution s = solve_attitude(r, config_);
    EXPECT_TRUE(s.qc & kQcNonFinite) << which;
    EXPECT_FALSE(s.inclination_deg || s.azimuth_magnetic_deg || s.toolface_deg || s.dip_deg)
        << which;
  }
}

TEST_F(ExactModelQcTest, rejects_inclinometer_angles_no_attitude_can_give) {
  SensorReading r = inclinometer_reading({30.0, 45.0, 10.0}, earth_);
  r.inclinometer = InclinometerAngles{60.0, 60.0};  // sin^2 + sin^2 = 1.5
  AttitudeSolution s = solve_attitude(r, config_);
  EXPECT_TRUE(s.qc & kQcInclinometerInconsistent);
  EXPECT_FALSE(s.inclination_deg);
  // Just beyond 1 by noise at horizontal is accepted as horizontal.
  r.inclinometer = InclinometerAngles{45.05, 45.0};
  s = solve_attitude(r, config_);
  EXPECT_FALSE(s.qc & kQcInclinometerInconsistent);
  EXPECT_NEAR(*s.inclination_deg, 90.0, 1e-9);
  r.inclinometer = InclinometerAngles{91.0, 0.0};
  EXPECT_TRUE(solve_attitude(r, config_).qc & kQcInclinometerInconsistent);
}

TEST_F(ExactModelQcTest, saturated_magnetometer_keeps_inclination_and_drops_magnetic_angles) {
  SensorReading r = inclinometer_reading({30.0, 45.0, 10.0}, earth_);
  r.sensor_status |= kMagnetometerOverflow;
  const AttitudeSolution s = solve_attitude(r, config_);
  EXPECT_TRUE(s.qc & kQcMagnetometerSaturated);
  EXPECT_NEAR(*s.inclination_deg, 30.0, 1e-6);
  EXPECT_NEAR(*s.gravity_toolface_deg, 10.0, 1e-5);
  EXPECT_FALSE(s.azimuth_magnetic_deg || s.magnetic_toolface_deg || s.dip_deg || s.total_field_nT);
}

TEST_F(ExactModelQcTest, zero_field_is_missing_not_north) {
  SensorReading r = inclinometer_reading({30.0, 45.0, 10.0}, earth_);
  r.field_nT.setZero();
  const AttitudeSolution s = solve_attitude(r, config_);
  EXPECT_TRUE(s.qc & kQcFieldMissing);
  EXPECT_FALSE(s.azimuth_magnetic_deg);
}

TEST_F(ExactModelQcTest, inclinometer_alarm_invalidates_the_reading) {
  SensorReading r = inclinometer_reading({30.0, 45.0, 10.0}, earth_);
  r.sensor_status |= kInclinometerAlarm;
  const AttitudeSolution s = solve_attitude(r, config_);
  EXPECT_TRUE(s.qc & kQcInclinometerAlarm);
  EXPECT_FALSE(s.inclination_deg);
}

TEST_F(ExactModelQcTest, accelerometer_far_from_one_g_is_rejected) {
  SensorReading r = accelerometer_reading({30.0, 45.0, 10.0}, earth_);
  *r.gravity_g *= 1.2;
  EXPECT_TRUE(solve_attitude(r, config_).qc & kQcGravityOutOfRange);
  r.gravity_g->setZero();
  EXPECT_FALSE(solve_attitude(r, config_).inclination_deg);
  r.gravity_g.reset();  // no gravity sensor at all
  EXPECT_TRUE(solve_attitude(r, config_).qc & kQcGravityOutOfRange);
}

TEST_F(ExactModelQcTest, flags_total_field_and_dip_outside_their_tolerances) {
  config_.reference.total_field_nT = 50000.0;
  config_.reference.dip_deg = 60.0;
  // GIVEN readings in a field 299 nT strong and 0.44 deg of dip away: within the defaults
  EXPECT_EQ(
      solve_attitude(accelerometer_reading({30.0, 45.0, 10.0}, {50299.0, 60.44, 1.0}), config_).qc &
          (kQcTotalFieldOutOfTolerance | kQcDipOutOfTolerance),
      0u);
  // WHEN the field is 301 nT strong and 0.46 deg off THEN both are flagged, angles still given
  const AttitudeSolution s =
      solve_attitude(accelerometer_reading({30.0, 45.0, 10.0}, {50301.0, 59.54, 1.0}), config_);
  EXPECT_TRUE(s.qc & kQcTotalFieldOutOfTolerance);
  EXPECT_TRUE(s.qc & kQcDipOutOfTolerance);
  EXPECT_TRUE(s.azimuth_magnetic_deg);
  // AND the tolerances are configurable
  config_.limits.total_field_tolerance_nT = 400.0;
  config_.limits.dip_tolerance_deg = 0.5;
  EXPECT_EQ(
      solve_attitude(accelerometer_reading({30.0, 45.0, 10.0}, {50301.0, 59.54, 1.0}), config_).qc &
          (kQcTotalFieldOutOfTolerance | kQcDipOutOfTolerance),
      0u);
}

TEST_F(ExactModelQcTest, azimuth_is_undefined_at_a_magnetic_pole) {
  const AttitudeSolution s =
      solve_attitude(accelerometer_reading({30.0, 45.0, 10.0}, {50000.0, 89.5, 1.0}), config_);
  EXPECT_TRUE(s.qc & kQcAzimuthUndefined);
  EXPECT_FALSE(s.azimuth_magnetic_deg);
  EXPECT_TRUE(s.inclination_deg);
}

}  // namespace
}  // namespace mwd::core
