#include "mwd/core/mag_calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mwd/core/angles.hpp"

namespace mwd::core {
namespace {

constexpr double kCountsPerGauss = 1300.0;
constexpr double kCountsPerNanotesla = kCountsPerGauss / kNanoteslaPerGauss;
constexpr double kFieldNanotesla = 50000.0;
constexpr double kDipDeg = 60.0;

class MagCalibrationTest : public ::testing::Test {
 protected:
  MagCalibrationTest() {
    hard_iron_nT_ << 3000.0, -1500.0, 800.0;
    // Symmetric, about 10% scale differences and a few percent cross-coupling.
    soft_iron_ << 1.08, 0.04, -0.03,  //
        0.04, 0.93, 0.05,             //
        -0.03, 0.05, 1.01;
  }

  // The Earth field seen by the tool in a uniformly random orientation.
  Eigen::Vector3d random_orientation_field() {
    const Eigen::Quaterniond q(normal_(rng_), normal_(rng_), normal_(rng_), normal_(rng_));
    const Eigen::Vector3d earth(kFieldNanotesla * std::cos(deg_to_rad(kDipDeg)), 0.0,
                                kFieldNanotesla * std::sin(deg_to_rad(kDipDeg)));
    return q.normalized() * earth;
  }

  // What the magnetometer reads, in counts, for a true field in the tool frame.
  Eigen::Vector3d to_counts(const Eigen::Vector3d& field_nT, double noise_counts) {
    Eigen::Vector3d counts = (soft_iron_ * field_nT + hard_iron_nT_) * kCountsPerNanotesla;
    for (int i = 0; i < 3; ++i) counts(i) += noise_counts * normal_(rng_);
    return counts;
  }

  std::vector<Eigen::Vector3d> random_samples(std::size_t n, double noise_counts) {
    std::vector<Eigen::Vector3d> samples;
    for (std::size_t i = 0; i < n; ++i) {
      samples.push_back(to_counts(random_orientation_field(), noise_counts));
    }
    return samples;
  }

  Eigen::Vector3d hard_iron_counts() const { return hard_iron_nT_ * kCountsPerNanotesla; }

  Eigen::Vector3d hard_iron_nT_;
  Eigen::Matrix3d soft_iron_;
  std::mt19937_64 rng_{20240611};
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// ---- gain and turntable ----

TEST_F(MagCalibrationTest, from_gain_scales_counts_to_nanotesla) {
  // GIVEN the HMC5843 default gain WHEN a gain-only calibration is made
  const MagCalibration calibration = MagCalibration::from_gain(1300.0);
  // THEN 1300 counts are one gauss, 100000 nT, on every axis, with no offset
  EXPECT_EQ(calibration.method, "gain");
  EXPECT_TRUE(calibration.offset_counts.isZero());
  EXPECT_TRUE(calibration.matrix.isApprox(Eigen::Matrix3d::Identity() * (1e5 / 1300.0)));
  const Eigen::Vector3d field = calibration.apply(Eigen::Vector3d(1300.0, -650.0, 0.0));
  EXPECT_NEAR(field.x(), 100000.0, 1e-9);
  EXPECT_NEAR(field.y(), -50000.0, 1e-9);
}

TEST_F(MagCalibrationTest, turntable_recovers_offset_and_scale_with_known_field) {
  // GIVEN extremes of axes with offsets (40, -20, 10) and half-ranges (300, 280, 320) counts
  const TurntableExtremes extremes{340.0, -260.0, 260.0, -300.0, 330.0, -310.0};
  // WHEN calibrated against a 25000 nT horizontal field
  const auto calibration = calibrate_turntable(extremes, 25000.0, kCountsPerGauss);
  // THEN offsets are the midpoints and each half-range maps to the field exactly
  ASSERT_TRUE(calibration.ok()) << calibration.status().message();
  EXPECT_EQ(calibration->method, "turntable");
  EXPECT_DOUBLE_EQ(calibration->offset_counts.x(), 40.0);
  EXPECT_DOUBLE_EQ(calibration->offset_counts.y(), -20.0);
  EXPECT_DOUBLE_EQ(calibration->offset_counts.z(), 10.0);
  EXPECT_DOUBLE_EQ(calibration->matrix(0, 0), 25000.0 / 300.0);
  EXPECT_DOUBLE_EQ(calibration->matrix(1, 1), 25000.0 / 280.0);
  EXPECT_DOUBLE_EQ(calibration->matrix(2, 2), 25000.0 / 320.0);
  EXPECT_TRUE((calibration->matrix - Eigen::Matrix3d(calibration->matrix.diagonal().asDiagonal()))
                  .isZero());
  EXPECT_NEAR(calibration->apply({340.0, 0.0, 0.0}).x(), 25000.0, 1e-9);
  EXPECT_NEAR(calibration->apply({0.0, -300.0, 0.0}).y(), -25000.0, 1e-9);
  EXPECT_NEAR(calibration->apply({0.0, 0.0, 330.0}).z(), 25000.0, 1e-9);
}

TEST_F(MagCalibrationTest, turntable_normalises_axes_to_x_without_known_field) {
  // GIVEN the same extremes WHEN no field is known
  const TurntableExtremes extremes{340.0, -260.0, 260.0, -300.0, 330.0, -310.0};
  const auto calibration = calibrate_turntable(extremes, std::nullopt, kCountsPerGauss);
  // THEN x keeps the nominal gain and y, z are scaled to read like x
  ASSERT_TRUE(calibration.ok()) << calibration.status().message();
  const double gain = 1e5 / kCountsPerGauss;
  EXPECT_DOUBLE_EQ(calibration->matrix(0, 0), gain);
  EXPECT_DOUBLE_EQ(calibration->matrix(1, 1), gain * 300.0 / 280.0);
  EXPECT_DOUBLE_EQ(calibration->matrix(2, 2), gain * 300.0 / 320.0);
  const double x_max = calibration->apply({340.0, 0.0, 0.0}).x();
  EXPECT_NEAR(calibration->apply({0.0, 260.0, 0.0}).y(), x_max, 1e-9);
  EXPECT_NEAR(calibration->apply({0.0, 0.0, 330.0}).z(), x_max, 1e-9);
}

TEST_F(MagCalibrationTest, turntable_refuses_axis_with_max_not_above_min) {
  // GIVEN a y axis whose max and min were swapped
  const TurntableExtremes extremes{340.0, -260.0, -300.0, 260.0, 330.0, -310.0};
  // WHEN calibrated THEN it refuses and names the axis
  const auto calibration = calibrate_turntable(extremes, 25000.0, kCountsPerGauss);
  ASSERT_FALSE(calibration.ok());
  EXPECT_EQ(calibration.status().code(), StatusCode::kInsufficientData);
  EXPECT_NE(calibration.status().message().find("y_max"), std::string::npos)
      << calibration.status().message();
}

TEST_F(MagCalibrationTest, turntable_refuses_non_finite_reading) {
  // GIVEN a NaN z reading WHEN calibrated THEN kInvalidArgument naming z
  TurntableExtremes extremes{340.0, -260.0, 260.0, -300.0, 330.0, -310.0};
  extremes.z_min = std::numeric_limits<double>::quiet_NaN();
  const auto calibration = calibrate_turntable(extremes, 25000.0, kCountsPerGauss);
  ASSERT_FALSE(calibration.ok());
  EXPECT_EQ(calibration.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(calibration.status().message().find("z reading"), std::string::npos)
      << calibration.status().message();
}

TEST_F(MagCalibrationTest, turntable_refuses_half_ranges_that_disagree_by_more_than_two) {
  // GIVEN a z axis read off north: half-range 100 counts against x's 300
  const TurntableExtremes extremes{340.0, -260.0, 260.0, -300.0, 110.0, -90.0};
  // WHEN calibrated THEN it refuses, naming both axes
  const auto calibration = calibrate_turntable(extremes, std::nullopt, kCountsPerGauss);
  ASSERT_FALSE(calibration.ok());
  EXPECT_EQ(calibration.status().code(), StatusCode::kInsufficientData);
  const std::string message = calibration.status().message();
  EXPECT_NE(message.find("x half-range"), std::string::npos) << message;
  EXPECT_NE(message.find("z half-range"), std::string::npos) << message;
}

TEST_F(MagCalibrationTest, turntable_refuses_non_positive_field_or_gain) {
  const TurntableExtremes extremes{340.0, -260.0, 260.0, -300.0, 330.0, -310.0};
  EXPECT_EQ(calibrate_turntable(extremes, -1.0, kCountsPerGauss).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(calibrate_turntable(extremes, std::nullopt, 0.0).status().code(),
            StatusCode::kInvalidArgument);
}

// ---- ellipsoid fit ----

TEST_F(MagCalibrationTest, recovers_known_hard_and_soft_iron) {
  // GIVEN 500 readings in random orientations with hard and soft iron and 0.1-count noise
  const auto samples = random_samples(500, 0.1);
  EllipsoidFitOptions options;
  options.reference_field_nT = kFieldNanotesla;
  // WHEN fitted
  const auto report = fit_ellipsoid(samples, options);
  // THEN the offset is the hard iron, the matrix undoes the soft iron and every corrected
  // reading has the reference magnitude
  ASSERT_TRUE(report.ok()) << report.status().message();
  const MagCalibration& calibration = report->calibration;
  EXPECT_EQ(calibration.method, "ellipsoid");
  EXPECT_EQ(report->sample_count, 500u);
  EXPECT_DOUBLE_EQ(report->field_nT, kFieldNanotesla);
  EXPECT_DOUBLE_EQ(report->coverage, 1.0);
  const double offset_error = (calibration.offset_counts - hard_iron_counts()).norm();
  EXPECT_LT(offset_error, 0.1) << "offset " << calibration.offset_counts.transpose();
  const Eigen::Matrix3d expected = soft_iron_.inverse() / kCountsPerNanotesla;
  EXPECT_LT((calibration.matrix - expected).norm() / expected.norm(), 1e-3);
  double worst = 0.0;
  for (const auto& s : samples) {
    worst = std::max(worst, std::abs(calibration.apply(s).norm() - kFieldNanotesla));
  }
  EXPECT_LT(worst, 50.0);
  EXPECT_LT(report->residual_rms_nT, 15.0);
  RecordProperty("offset_error_counts", std::to_string(offset_error));
  RecordProperty("residual_rms_nT", std::to_string(report->residual_rms_nT));
}

TEST_F(MagCalibrationTest, recovers_hard_iron_from_quantised_counts) {
  // GIVEN 300 readings rounded to whole counts, as the HMC5843 gives them (1 count = 77 nT)
  auto samples = random_samples(300, 0.0);
  for (auto& s : samples) s = s.array().round().matrix();
  EllipsoidFitOptions options;
  options.reference_field_nT = kFieldNanotesla;
  // WHEN fitted
  const auto report = fit_ellipsoid(samples, options);
  // THEN the offset is within a count and the residual is the quantisation's (~22 nT RMS)
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_LT((report->calibration.offset_counts - hard_iron_counts()).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT(report->residual_rms_nT, 40.0);
  EXPECT_GT(report->residual_rms_nT, 5.0);
}

TEST_F(MagCalibrationTest, scales_to_geometric_mean_radius_without_reference) {
  // GIVEN noise-free readings WHEN fitted without a reference field
  const auto samples = random_samples(200, 0.0);
  const auto report = fit_ellipsoid(samples, {});
  // THEN the radius is the ellipsoid's geometric mean radius in nT: the field times
  // det(soft iron)^(1/3), and the corrected readings have that magnitude
  ASSERT_TRUE(report.ok()) << report.status().message();
  const double expected = kFieldNanotesla * std::cbrt(soft_iron_.determinant());
  EXPECT_NEAR(report->field_nT, expected, 1e-6 * expected);
  EXPECT_LT(report->residual_rms_nT, 1e-6);
  for (const auto& s : samples) {
    EXPECT_NEAR(report->calibration.apply(s).norm(), report->field_nT, 1e-6);
  }
}

TEST_F(MagCalibrationTest, refuses_too_few_samples) {
  // GIVEN 20 samples against the default minimum of 30
  const auto samples = random_samples(20, 0.1);
  // WHEN fitted THEN kInsufficientData saying how many there were
  const auto report = fit_ellipsoid(samples, {});
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kInsufficientData);
  EXPECT_NE(report.status().message().find("20 samples"), std::string::npos)
      << report.status().message();
}

TEST_F(MagCalibrationTest, refuses_samples_all_in_one_plane) {
  // GIVEN a tool only turned about its axis with the field in the x-y plane
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < 200; ++i) {
    const double phi = 2.0 * kPi * i / 200.0;
    samples.push_back(
        to_counts(kFieldNanotesla * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0), 0.1));
  }
  // WHEN fitted THEN refused for coverage: 8 of 26 sectors
  const auto report = fit_ellipsoid(samples, {});
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kInsufficientData);
  EXPECT_NE(report.status().message().find("orientation sectors"), std::string::npos)
      << report.status().message();
}

TEST_F(MagCalibrationTest, refuses_samples_in_one_cap) {
  // GIVEN field directions all within 60 deg of +z, noise-free, so the quadric fits exactly
  std::vector<Eigen::Vector3d> samples;
  while (samples.size() < 300) {
    const Eigen::Vector3d d = random_orientation_field().normalized();
    if (d.z() < std::cos(deg_to_rad(60.0))) continue;
    samples.push_back(to_counts(kFieldNanotesla * d, 0.0));
  }
  // WHEN fitted THEN refused for coverage, seen from the fitted centre (9 of 26 sectors)
  const auto report = fit_ellipsoid(samples, {});
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kInsufficientData);
  EXPECT_NE(report.status().message().find("fitted centre"), std::string::npos)
      << report.status().message();
  EXPECT_NE(report.status().message().find("34.6154%"), std::string::npos)
      << report.status().message();
}

TEST_F(MagCalibrationTest, refuses_quadric_that_is_not_an_ellipsoid) {
  // GIVEN points on a hyperboloid x^2 + y^2 - z^2 = r^2, spread widely around its centre
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 9; ++j) {
      const double phi = 2.0 * kPi * i / 40.0;
      const double t = -1.0 + 0.25 * j;
      samples.emplace_back(500.0 * std::cosh(t) * std::cos(phi),
                           500.0 * std::cosh(t) * std::sin(phi), 500.0 * std::sinh(t));
    }
  }
  // WHEN fitted THEN refused: the quadric is not an ellipsoid
  const auto report = fit_ellipsoid(samples, {});
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kInsufficientData);
  EXPECT_NE(report.status().message().find("not an ellipsoid"), std::string::npos)
      << report.status().message();
}

TEST_F(MagCalibrationTest, refuses_non_finite_sample) {
  // GIVEN good samples and one infinite one WHEN fitted THEN kInvalidArgument naming it
  auto samples = random_samples(100, 0.1);
  samples[42].y() = std::numeric_limits<double>::infinity();
  const auto report = fit_ellipsoid(samples, {});
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(report.status().message().find("sample 42"), std::string::npos)
      << report.status().message();
}

TEST_F(MagCalibrationTest, coverage_counts_nearest_sector_of_each_sample) {
  // GIVEN the six axis directions around a centre, twice each
  const Eigen::Vector3d centre(10.0, 20.0, 30.0);
  std::vector<Eigen::Vector3d> samples;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0, 2.0, -2.0}) {
      samples.push_back(centre + sign * Eigen::Vector3d::Unit(axis));
    }
  }
  samples.push_back(centre);  // belongs to no sector
  // WHEN coverage is measured THEN six sectors of 26 are hit; from far away, only one
  EXPECT_DOUBLE_EQ(orientation_coverage(samples, centre), 6.0 / 26.0);
  EXPECT_DOUBLE_EQ(orientation_coverage(samples, Eigen::Vector3d(1e6, 0.0, 0.0)), 1.0 / 26.0);
}

}  // namespace
}  // namespace mwd::core
