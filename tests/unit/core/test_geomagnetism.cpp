// The spherical-harmonic evaluation on coefficient sets whose field is known in closed form;
// NOAA's published test values are checked with the real models in tests/unit/common.
#include "mwd/core/geomagnetism.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mwd::core {
namespace {

constexpr double kReferenceRadiusKm = 6371.2;
constexpr double kEquatorRadiusKm = 6378.137;
constexpr double kPolarRadiusKm = 6356.752314245;

GeomagneticCoefficients empty_model(int degree) {
  GeomagneticCoefficients c;
  c.name = "TEST";
  c.epoch_year = 2025.0;
  c.valid_from_year = 2025.0;
  c.valid_until_year = 2030.0;
  c.degree = degree;
  const auto count = static_cast<std::size_t>(geomagnetic_coefficient_count(degree));
  c.g_nT.assign(count, 0.0);
  c.h_nT.assign(count, 0.0);
  c.g_dot_nT_per_year.assign(count, 0.0);
  c.h_dot_nT_per_year.assign(count, 0.0);
  return c;
}

// An axial dipole g10 = -30000 nT, drifting +10 nT/year.
GeomagneticCoefficients axial_dipole() {
  GeomagneticCoefficients c = empty_model(1);
  c.g_nT[geomagnetic_index(1, 0)] = -30000.0;
  c.g_dot_nT_per_year[geomagnetic_index(1, 0)] = 10.0;
  return c;
}

TEST(GeomagnetismTest, axial_dipole_on_the_equator_points_north_with_its_closed_form) {
  // GIVEN an axial dipole, WHEN evaluated on the equator at sea level 2.5 years after epoch
  const auto field = evaluate_geomagnetic_field(axial_dipole(), {0.0, 37.0, 0.0}, 2027.5);
  ASSERT_TRUE(field.ok()) << field.status().message();
  // THEN X = -(a/r)^3 g10(t) with r the equatorial radius, Y = Z = 0
  const double ratio = kReferenceRadiusKm / kEquatorRadiusKm;
  const double g10 = -30000.0 + 2.5 * 10.0;
  EXPECT_NEAR(field->north_nT, -std::pow(ratio, 3) * g10, 1e-9);
  EXPECT_NEAR(field->east_nT, 0.0, 1e-9);
  EXPECT_NEAR(field->down_nT, 0.0, 1e-9);
  EXPECT_NEAR(field->inclination_deg, 0.0, 1e-12);
  EXPECT_NEAR(field->declination_deg, 0.0, 1e-12);
  EXPECT_FALSE(field->grid_variation_deg.has_value());
}

TEST(GeomagnetismTest, axial_dipole_at_both_poles_is_vertical_with_its_closed_form) {
  for (double latitude : {90.0, -90.0}) {
    // GIVEN a pole 10 km above the ellipsoid, WHEN evaluated at the epoch
    const auto field = evaluate_geomagnetic_field(axial_dipole(), {latitude, 0.0, 10.0}, 2025.0);
    ASSERT_TRUE(field.ok()) << field.status().message();
    // THEN Z = -2 (a/r)^3 g10 sin(lat), r the polar radius + 10 km, and no horizontal field
    const double ratio = kReferenceRadiusKm / (kPolarRadiusKm + 10.0);
    EXPECT_NEAR(field->down_nT, 2.0 * std::pow(ratio, 3) * 30000.0 * (latitude > 0 ? 1 : -1), 1e-6);
    EXPECT_NEAR(field->horizontal_nT, 0.0, 1e-6);
    EXPECT_NEAR(std::abs(field->inclination_deg), 90.0, 1e-9);
  }
}

// A field with every term of degree 3 set, so that every Legendre branch is used.
GeomagneticCoefficients full_degree_3() {
  GeomagneticCoefficients c = empty_model(3);
  double value = -29000.0;
  for (int n = 1; n <= 3; ++n) {
    for (int m = 0; m <= n; ++m) {
      c.g_nT[geomagnetic_index(n, m)] = value;
      if (m > 0) c.h_nT[geomagnetic_index(n, m)] = -0.37 * value + 100.0 * m;
      value *= -0.31;
    }
  }
  return c;
}

TEST(GeomagnetismTest, field_at_a_pole_is_the_limit_of_the_field_near_it) {
  const GeomagneticCoefficients model = full_degree_3();
  for (double latitude : {90.0, -90.0}) {
    for (double longitude : {0.0, 75.0, -140.0}) {
      // GIVEN the pole itself and a point 1e-7 degree from it on the same meridian
      const double near = latitude > 0 ? latitude - 1e-7 : latitude + 1e-7;
      const auto at = evaluate_geomagnetic_field(model, {latitude, longitude, 0.0}, 2026.0);
      const auto by = evaluate_geomagnetic_field(model, {near, longitude, 0.0}, 2026.0);
      ASSERT_TRUE(at.ok() && by.ok());
      // THEN every component agrees (the pole's special sum is the limit of the general one)
      EXPECT_NEAR(at->north_nT, by->north_nT, 0.01) << latitude << " " << longitude;
      EXPECT_NEAR(at->east_nT, by->east_nT, 0.01) << latitude << " " << longitude;
      EXPECT_NEAR(at->down_nT, by->down_nT, 0.01) << latitude << " " << longitude;
      ASSERT_TRUE(at->grid_variation_deg.has_value());
    }
  }
}

TEST(GeomagnetismTest, the_date_line_is_continuous_and_longitudes_wrap) {
  const GeomagneticCoefficients model = full_degree_3();
  // GIVEN points either side of the date line and the same meridians named two ways
  const auto west = evaluate_geomagnetic_field(model, {30.0, 179.9999999, 1.0}, 2025.5);
  const auto east = evaluate_geomagnetic_field(model, {30.0, -179.9999999, 1.0}, 2025.5);
  const auto as_240 = evaluate_geomagnetic_field(model, {-80.0, 240.0, 0.0}, 2025.5);
  const auto as_minus_120 = evaluate_geomagnetic_field(model, {-80.0, -120.0, 0.0}, 2025.5);
  ASSERT_TRUE(west.ok() && east.ok() && as_240.ok() && as_minus_120.ok());
  // THEN the field does not jump, and 240 is -120 (grid variation included)
  EXPECT_NEAR(west->north_nT, east->north_nT, 1e-3);
  EXPECT_NEAR(west->east_nT, east->east_nT, 1e-3);
  EXPECT_NEAR(west->down_nT, east->down_nT, 1e-3);
  EXPECT_NEAR(as_240->east_nT, as_minus_120->east_nT, 1e-6);
  EXPECT_NEAR(as_240->declination_deg, as_minus_120->declination_deg, 1e-9);
  ASSERT_TRUE(as_240->grid_variation_deg && as_minus_120->grid_variation_deg);
  EXPECT_NEAR(*as_240->grid_variation_deg, *as_minus_120->grid_variation_deg, 1e-9);
  EXPECT_NEAR(*as_minus_120->grid_variation_deg, as_minus_120->declination_deg - 120.0, 1e-9);
}

TEST(GeomagnetismTest, grid_variation_is_defined_from_55_degrees_poleward) {
  const GeomagneticCoefficients model = full_degree_3();
  // GIVEN latitudes just inside and outside the polar grids
  for (const auto& [latitude, defined] : {std::pair{55.0, true}, std::pair{54.999, false},
                                          std::pair{-55.0, true}, std::pair{-54.999, false}}) {
    const auto field = evaluate_geomagnetic_field(model, {latitude, 20.0, 0.0}, 2025.0);
    ASSERT_TRUE(field.ok());
    // THEN GV exists only poleward, D - lon in the north and D + lon in the south
    EXPECT_EQ(field->grid_variation_deg.has_value(), defined) << latitude;
    if (defined) {
      const double expected = field->declination_deg + (latitude > 0 ? -20.0 : 20.0);
      EXPECT_NEAR(*field->grid_variation_deg, expected, 1e-9);
    }
  }
}

TEST(GeomagnetismTest, height_lowers_the_dipole_field_as_the_cube_of_the_radius) {
  // GIVEN the equator at 0 and at 1000 km, WHEN evaluated
  const auto low = evaluate_geomagnetic_field(axial_dipole(), {0.0, 0.0, 0.0}, 2025.0);
  const auto high = evaluate_geomagnetic_field(axial_dipole(), {0.0, 0.0, 1000.0}, 2025.0);
  ASSERT_TRUE(low.ok() && high.ok());
  // THEN F scales by (r0/r1)^3
  EXPECT_NEAR(high->total_nT / low->total_nT,
              std::pow(kEquatorRadiusKm / (kEquatorRadiusKm + 1000.0), 3), 1e-12);
}

TEST(GeomagnetismTest, refuses_dates_outside_the_window_and_bad_positions) {
  const GeomagneticCoefficients model = axial_dipole();
  // GIVEN dates just outside the window, THEN clear errors naming the window
  const auto early = evaluate_geomagnetic_field(model, {0.0, 0.0, 0.0}, 2024.999);
  ASSERT_FALSE(early.ok());
  EXPECT_EQ(early.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(early.status().message(),
            "date 2024.999 is outside TEST's validity window 2025 to 2030");
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {0.0, 0.0, 0.0}, 2030.001).ok());
  // AND the window's ends are inside it
  EXPECT_TRUE(evaluate_geomagnetic_field(model, {0.0, 0.0, 0.0}, 2025.0).ok());
  EXPECT_TRUE(evaluate_geomagnetic_field(model, {0.0, 0.0, 0.0}, 2030.0).ok());
  // AND positions outside the model's domain are refused
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {90.0001, 0.0, 0.0}, 2026.0).ok());
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {std::nan(""), 0.0, 0.0}, 2026.0).ok());
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {0.0, INFINITY, 0.0}, 2026.0).ok());
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {0.0, 0.0, -10.5}, 2026.0).ok());
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {0.0, 0.0, 1000.5}, 2026.0).ok());
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {0.0, 0.0, 0.0}, std::nan("")).ok());
}

TEST(GeomagnetismTest, refuses_inconsistent_coefficients) {
  GeomagneticCoefficients model = axial_dipole();
  model.h_nT.pop_back();
  EXPECT_FALSE(validate_geomagnetic_coefficients(model).ok());
  model = axial_dipole();
  model.g_nT[1] = std::nan("");
  EXPECT_FALSE(validate_geomagnetic_coefficients(model).ok());
  model = axial_dipole();
  model.valid_until_year = model.valid_from_year;
  EXPECT_FALSE(validate_geomagnetic_coefficients(model).ok());
  model = empty_model(kMaxGeomagneticDegree + 1);
  EXPECT_FALSE(validate_geomagnetic_coefficients(model).ok());
  EXPECT_FALSE(evaluate_geomagnetic_field(model, {0.0, 0.0, 0.0}, 2026.0).ok());
}

TEST(GeomagnetismTest, decimal_years_follow_noaa) {
  EXPECT_DOUBLE_EQ(*decimal_year_from_date(2025, 1, 1), 2025.0);
  EXPECT_DOUBLE_EQ(*decimal_year_from_date(2025, 7, 2), 2025.0 + 182.0 / 365.0);
  EXPECT_DOUBLE_EQ(*decimal_year_from_date(2028, 12, 31), 2028.0 + 365.0 / 366.0);
  EXPECT_DOUBLE_EQ(*decimal_year_from_date(2024, 2, 29), 2024.0 + 59.0 / 366.0);
  EXPECT_FALSE(decimal_year_from_date(2025, 2, 29).ok());
  EXPECT_FALSE(decimal_year_from_date(2025, 13, 1).ok());
  EXPECT_FALSE(decimal_year_from_date(2025, 4, 31).ok());
  // 2027-07-02T18:00:00Z and 1969-12-31T23:59:59Z
  EXPECT_DOUBLE_EQ(decimal_year_from_unix_ns(1814551200LL * 1000000000LL),
                   *decimal_year_from_date(2027, 7, 2));
  EXPECT_DOUBLE_EQ(decimal_year_from_unix_ns(-1000000000LL), *decimal_year_from_date(1969, 12, 31));
}

}  // namespace
}  // namespace mwd::core
