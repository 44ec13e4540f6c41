// The error model's propagation against closed forms on straight holes, its ellipse, and its
// refusals. (ISCWSA's published well #1 is in test_iscwsa_error_model.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mwd/core/survey/error_model.hpp"

namespace mwd::core::survey {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::vector<UncertaintyStation> straight_hole(double inc_deg, double azi_deg, int count,
                                              double step_m) {
  std::vector<UncertaintyStation> stations;
  for (int i = 0; i < count; ++i) stations.push_back({i * step_m, inc_deg, azi_deg});
  return stations;
}

ErrorModel one_term(const std::string& weighting, double magnitude, ErrorPropagation propagation,
                    bool first_leg_whole = true) {
  return ErrorModel{"test", {{"T", weighting, magnitude, propagation}}, first_leg_whole};
}

TEST(ErrorModel, DepthScaleOnAVerticalHoleIsDepthTimesScale) {
  // GIVEN a vertical hole and a systematic depth scale error of 5.6e-4
  const auto stations = straight_hole(0.0, 0.0, 11, 100.0);
  // WHEN it is propagated
  auto result =
      survey_uncertainty(stations, {}, one_term("DSF", 5.6e-4, ErrorPropagation::kSystematic));
  ASSERT_TRUE(result.ok()) << result.status().message();
  // THEN the vertical error at each station is md * scale, nothing horizontal
  for (std::size_t k = 0; k < stations.size(); ++k) {
    EXPECT_NEAR(std::sqrt(result->total[k](2, 2)), stations[k].md_m * 5.6e-4, 1e-12) << k;
    EXPECT_NEAR(result->total[k](0, 0) + result->total[k](1, 1), 0.0, 1e-20) << k;
  }
}

TEST(ErrorModel, RandomDepthErrorDoesNotAccumulateOnAStraightHole) {
  // GIVEN a vertical hole and a random depth reference error of 0.35 m
  const auto stations = straight_hole(0.0, 0.0, 6, 30.0);
  auto result = survey_uncertainty(stations, {}, one_term("DREF", 0.35, ErrorPropagation::kRandom));
  ASSERT_TRUE(result.ok());
  // THEN each station's own error is all there is (the legs on both sides cancel), 0 at the tie-on
  EXPECT_EQ(result->total[0](2, 2), 0.0);
  for (std::size_t k = 1; k < stations.size(); ++k) {
    EXPECT_NEAR(result->total[k](2, 2), 0.35 * 0.35, 1e-12) << k;
  }
}

TEST(ErrorModel, SystematicAzimuthErrorOnAHorizontalHoleIsLateralOverTheWholeHole) {
  // GIVEN a horizontal hole due north and a systematic azimuth error of 0.36 deg
  const auto stations = straight_hole(90.0, 0.0, 9, 50.0);
  for (bool whole : {true, false}) {
    auto result = survey_uncertainty(
        stations, {}, one_term("AZ", 0.36 * kDeg, ErrorPropagation::kSystematic, whole));
    ASSERT_TRUE(result.ok());
    // THEN the east error is the angle times the length drilled from the tie-on (Rev 5), or
    // less the half first leg (Rev 4)
    for (std::size_t k = 1; k < stations.size(); ++k) {
      const double length = stations[k].md_m - (whole ? 0.0 : 25.0);
      EXPECT_NEAR(std::sqrt(result->total[k](1, 1)), 0.36 * kDeg * length, 1e-9) << k;
      EXPECT_NEAR(result->total[k](0, 0), 0.0, 1e-18);
      EXPECT_NEAR(result->total[k](2, 2), 0.0, 1e-18);
    }
  }
}

TEST(ErrorModel, RandomAzimuthErrorAddsStationsInQuadrature) {
  // GIVEN the same hole with a random azimuth error
  const auto stations = straight_hole(90.0, 0.0, 5, 50.0);
  const double a = 0.1 * kDeg;
  auto result = survey_uncertainty(stations, {}, one_term("AZ", a, ErrorPropagation::kRandom));
  ASSERT_TRUE(result.ok());
  // THEN the variance is the sum over stations of (angle * half the legs they end)^2: the
  // first station over its whole leg and half the next, the last over half its leg
  double expected = 0.0;
  for (std::size_t k = 1; k < stations.size(); ++k) {
    const double here = (k == 1 ? 50.0 : 25.0) * a;
    EXPECT_NEAR(result->total[k](1, 1), expected + here * here, 1e-12) << k;
    const double both = here + 25.0 * a;
    expected += both * both;
  }
}

TEST(ErrorModel, WellByWellAndGlobalPropagateAsSystematicWithinOneWell) {
  const auto stations = straight_hole(60.0, 75.0, 7, 30.0);
  auto systematic =
      survey_uncertainty(stations, {}, one_term("AZ", 0.01, ErrorPropagation::kSystematic));
  for (auto propagation : {ErrorPropagation::kWellByWell, ErrorPropagation::kGlobal}) {
    auto other = survey_uncertainty(stations, {}, one_term("AZ", 0.01, propagation));
    ASSERT_TRUE(other.ok());
    for (std::size_t k = 0; k < stations.size(); ++k) {
      EXPECT_TRUE(other->total[k].isApprox(systematic->total[k], 1e-15)) << k;
    }
  }
}

TEST(ErrorModel, EllipseOfARotatedCovariance) {
  // GIVEN a horizontal covariance with sigmas 2 m and 1 m, its major axis at 30 deg from north
  const double c = std::cos(30.0 * kDeg), s = std::sin(30.0 * kDeg);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  const Eigen::Matrix2d h = r * Eigen::Vector2d(4.0, 1.0).asDiagonal() * r.transpose();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.topLeftCorner<2, 2>() = h;
  cov(2, 2) = 9.0;
  // WHEN its 2-sigma ellipse is taken
  const ErrorEllipse e = error_ellipse(cov, 2.0);
  // THEN the axes are 4 m and 2 m, the major one at 30 deg, the vertical 6 m
  EXPECT_NEAR(e.semi_major_m, 4.0, 1e-12);
  EXPECT_NEAR(e.semi_minor_m, 2.0, 1e-12);
  EXPECT_NEAR(e.major_azimuth_deg, 30.0, 1e-9);
  EXPECT_NEAR(e.vertical_m, 6.0, 1e-12);
  // AND the mirror image's major axis is reported at 150 deg, within [0, 180)
  Eigen::Matrix3d mirrored = cov;
  mirrored(0, 1) = mirrored(1, 0) = -cov(0, 1);
  EXPECT_NEAR(error_ellipse(mirrored, 1.0).major_azimuth_deg, 150.0, 1e-9);
}

TEST(ErrorModel, RefusesBadInput) {
  const ErrorModel model = one_term("AZ", 0.01, ErrorPropagation::kSystematic);
  // GIVEN no station, md going back, an inclination of 190, a dip of 90, an unknown function
  EXPECT_EQ(survey_uncertainty({}, {}, model).status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(survey_uncertainty({{0, 0, 0}, {10, 1, 0}, {5, 2, 0}}, {}, model).ok());
  EXPECT_FALSE(survey_uncertainty({{0, 0, 0}, {10, 190, 0}}, {}, model).ok());
  EXPECT_FALSE(survey_uncertainty({{0, 0, 0}, {10, 1, 0}}, {9.8, 50000, 90, 0}, model).ok());
  EXPECT_FALSE(survey_uncertainty({{0, 0, 0}, {10, 1, std::nan("")}}, {}, model).ok());
  const auto unknown = survey_uncertainty({{0, 0, 0}, {10, 1, 0}}, {},
                                          one_term("NOPE", 1.0, ErrorPropagation::kRandom));
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("NOPE"), std::string::npos);
  // AND units and propagation letters it does not know
  EXPECT_FALSE(magnitude_in_model_units(1.0, "furlong").ok());
  EXPECT_FALSE(magnitude_in_model_units(-1.0, "m").ok());
  EXPECT_NEAR(*magnitude_in_model_units(0.36, "deg"), 0.36 * kDeg, 1e-18);
  EXPECT_FALSE(parse_error_propagation("X").ok());
  EXPECT_EQ(*parse_error_propagation("W"), ErrorPropagation::kWellByWell);
}

}  // namespace
}  // namespace mwd::core::survey
