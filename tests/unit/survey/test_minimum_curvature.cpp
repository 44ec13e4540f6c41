// Minimum curvature against closed-form geometry, and its edge cases and refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mwd/core/angles.hpp"
#include "mwd/core/survey/minimum_curvature.hpp"
#include "mwd/core/survey/trajectory.hpp"

namespace mwd::core::survey {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TrajectoryOptions with_tie_on(double md, double inc, double azi, double tvd = 0.0,
                              double north = 0.0, double east = 0.0) {
  TrajectoryOptions options;
  options.tie_on = TieOn{md, inc, azi, tvd, north, east};
  return options;
}

std::vector<TrajectoryPoint> run(const std::vector<Station>& stations,
                                 const TrajectoryOptions& options) {
  auto points = compute_trajectory(stations, options);
  EXPECT_TRUE(points.ok()) << points.status().message();
  return points.ok() ? *points : std::vector<TrajectoryPoint>{};
}

class MinimumCurvatureTest : public ::testing::Test {};

TEST_F(MinimumCurvatureTest, reproduces_a_circular_arc_in_a_vertical_plane_exactly) {
  // GIVEN a hole that builds at a constant 3 deg/30 m from vertical to 170 deg, at several
  // azimuths and station spacings (a circular arc: minimum curvature's own model)
  const double build_rad_per_m = deg_to_rad(3.0) / 30.0;
  const double radius = 1.0 / build_rad_per_m;
  double worst = 0.0;
  for (double azi : {0.0, 45.0, 137.0, 359.5}) {
    for (double spacing : {1.0, 10.0, 30.0, 97.3}) {
      std::vector<Station> stations;
      for (double md = spacing; md <= 1700.0; md += spacing) {
        stations.push_back({md, rad_to_deg(md * build_rad_per_m), azi});
      }
      // WHEN the trajectory is computed from a vertical tie-on at the surface
      const auto points = run(stations, with_tie_on(0.0, 0.0, azi));
      ASSERT_EQ(points.size(), stations.size());
      // THEN every station sits on the arc: TVD = R sin(k md), offset = R (1 - cos(k md))
      for (const auto& p : points) {
        const double angle = p.md * build_rad_per_m;
        const double offset = radius * (1.0 - std::cos(angle));
        const double a = deg_to_rad(azi);
        worst = std::max({worst, std::fabs(p.tvd - radius * std::sin(angle)),
                          std::fabs(p.north - offset * std::cos(a)),
                          std::fabs(p.east - offset * std::sin(a))});
        EXPECT_NEAR(p.dls, 3.0, 1e-9) << "md " << p.md;
      }
    }
  }
  EXPECT_LT(worst, 1e-8);
  std::cout << "[ figures  ] vertical arc, max position error " << worst << " m\n";
}

TEST_F(MinimumCurvatureTest, reproduces_a_horizontal_circle_across_north_exactly) {
  // GIVEN a horizontal hole turning right at 4 deg/30 m from azimuth 300 through 0 to 160
  const double turn_rad_per_m = deg_to_rad(4.0) / 30.0;
  const double a0 = deg_to_rad(300.0);
  std::vector<Station> stations;
  for (double md = 1015.0; md <= 2600.0; md += 15.0) {
    const double azi = wrap_360_deg(300.0 + rad_to_deg((md - 1000.0) * turn_rad_per_m));
    stations.push_back({md, 90.0, azi});
  }
  // WHEN it is computed from a tie-on at the start of the turn
  const auto points = run(stations, with_tie_on(1000.0, 90.0, 300.0, 800.0, 10.0, 20.0));
  ASSERT_EQ(points.size(), stations.size());
  // THEN the stations lie on the circle and TVD stays put
  double worst = 0.0;
  for (const auto& p : points) {
    const double a = a0 + (p.md - 1000.0) * turn_rad_per_m;
    const double north = 10.0 + (std::sin(a) - std::sin(a0)) / turn_rad_per_m;
    const double east = 20.0 + (std::cos(a0) - std::cos(a)) / turn_rad_per_m;
    worst = std::max(
        {worst, std::fabs(p.north - north), std::fabs(p.east - east), std::fabs(p.tvd - 800.0)});
    EXPECT_NEAR(p.dogleg_deg, 2.0, 1e-9);
  }
  EXPECT_LT(worst, 1e-8);
}

TEST_F(MinimumCurvatureTest, converges_on_a_helix_at_second_order) {
  // GIVEN a helix: inclination 30 deg, azimuth turning 2 deg/30 m (not a circular arc, so
  // minimum curvature is only an approximation that improves with finer stations)
  const double inc = deg_to_rad(30.0);
  const double turn = deg_to_rad(2.0) / 30.0;
  auto max_error = [&](double spacing) {
    std::vector<Station> stations;
    for (double md = spacing; md <= 1800.0 + 1e-9; md += spacing) {
      stations.push_back({md, 30.0, wrap_360_deg(rad_to_deg(md * turn))});
    }
    const auto points = run(stations, with_tie_on(0.0, 30.0, 0.0));
    double worst = 0.0;
    for (const auto& p : points) {
      const double a = p.md * turn;
      worst = std::max({worst, std::fabs(p.tvd - p.md * std::cos(inc)),
                        std::fabs(p.north - std::sin(inc) * std::sin(a) / turn),
                        std::fabs(p.east - std::sin(inc) * (1.0 - std::cos(a)) / turn)});
      // the dogleg between stations is the exact angle between the tangents
      EXPECT_NEAR(p.dogleg_deg,
                  rad_to_deg(2.0 * std::asin(std::sin(inc) * std::sin(turn * spacing / 2))), 1e-11);
    }
    return worst;
  };
  // WHEN the station spacing halves
  const double coarse = max_error(60.0), fine = max_error(30.0), finer = max_error(15.0);
  // THEN the error falls fourfold, and is small at ordinary spacing
  EXPECT_NEAR(coarse / fine, 4.0, 0.2);
  EXPECT_NEAR(fine / finer, 4.0, 0.2);
  EXPECT_LT(fine, 0.05);
  EXPECT_GT(fine, 1e-6);  // not exact: the helix is not an arc
  std::cout << "[ figures  ] helix max error: 60 m " << coarse << ", 30 m " << fine << ", 15 m "
            << finer << "\n";
}

TEST_F(MinimumCurvatureTest, puts_a_straight_slant_hole_on_its_line) {
  // GIVEN a straight hole at 37.5 deg towards 222.2 deg
  std::vector<Station> stations;
  for (double md = 100.0; md <= 3000.0; md += 33.3) stations.push_back({md, 37.5, 222.2});
  // WHEN computed from a tie-on on the same line
  const auto points = run(stations, with_tie_on(50.0, 37.5, 222.2, 10.0, 1.0, 2.0));
  // THEN positions are on the line and the dogleg is zero
  const double i = deg_to_rad(37.5), a = deg_to_rad(222.2);
  for (const auto& p : points) {
    const double along = p.md - 50.0;
    EXPECT_NEAR(p.tvd, 10.0 + along * std::cos(i), 1e-9);
    EXPECT_NEAR(p.north, 1.0 + along * std::sin(i) * std::cos(a), 1e-9);
    EXPECT_NEAR(p.east, 2.0 + along * std::sin(i) * std::sin(a), 1e-9);
    EXPECT_EQ(p.dogleg_deg, 0.0);
    EXPECT_EQ(p.dls, 0.0);
  }
}

TEST_F(MinimumCurvatureTest, ignores_azimuth_of_vertical_stations) {
  // GIVEN vertical stations whose azimuth cells hold arbitrary values
  const auto points =
      run({{100, 0, 0}, {130, 0, 90}, {160, 0, 271.5}, {190, 0, 360}}, with_tie_on(0, 0, 45));
  // THEN the hole goes straight down with no dogleg
  ASSERT_EQ(points.size(), 4U);
  for (const auto& p : points) {
    EXPECT_DOUBLE_EQ(p.tvd, p.md);
    EXPECT_EQ(p.north, 0.0);
    EXPECT_EQ(p.east, 0.0);
    EXPECT_EQ(p.dogleg_deg, 0.0);
    EXPECT_FALSE(p.closure_azimuth_deg.has_value());  // no direction at the origin
  }
  EXPECT_EQ(points[3].azi_deg, 0.0);  // 360 is reported as 0
}

TEST_F(MinimumCurvatureTest, wraps_azimuth_across_north) {
  // GIVEN horizontal stations at 359 and 1 deg, 30 m apart
  const auto points = run({{1000, 90, 359}, {1030, 90, 1}}, {});
  // THEN the dogleg is 2 deg, not 358, and the hole runs due north
  ASSERT_EQ(points.size(), 2U);
  EXPECT_NEAR(points[1].dogleg_deg, 2.0, 1e-12);
  EXPECT_NEAR(points[1].dls, 2.0, 1e-12);
  const double beta = deg_to_rad(2.0), radius = 30.0 / beta;
  EXPECT_NEAR(points[1].north, 2.0 * radius * std::sin(beta / 2), 1e-10);
  EXPECT_NEAR(points[1].east, 0.0, 1e-12);
  EXPECT_NEAR(points[1].tvd, 0.0, 1e-12);
  // AND the closure of a hole just east of due north is just above 0, not 360
  EXPECT_NEAR(*points[1].closure_azimuth_deg, 0.0, 1e-9);
}

TEST_F(MinimumCurvatureTest, stays_on_a_horizontal_plane) {
  // GIVEN a horizontal hole that turns
  const auto points =
      run({{2000, 90, 10}, {2030, 90, 20}, {2060, 90, 35}}, with_tie_on(1970, 90, 10, 1500));
  for (const auto& p : points) EXPECT_NEAR(p.tvd, 1500.0, 1e-9);
  EXPECT_NEAR(points[2].dogleg_deg, 15.0, 1e-10);
}

TEST_F(MinimumCurvatureTest, measures_tiny_and_near_180_degree_doglegs_accurately) {
  // GIVEN tangents 1e-9 rad apart, and ones 1e-7 rad short of opposite
  // THEN the dogleg is that angle (a 1 - cos form would return 0 or noise)
  const double inc2 = 0.3 + 1e-9;
  EXPECT_NEAR(dogleg_rad(0.3, 1.0, inc2, 1.0), inc2 - 0.3, 1e-22);
  EXPECT_NEAR(dogleg_rad(kPi / 2, 0.0, kPi / 2, 1e-9), 1e-9, 1e-22);
  EXPECT_NEAR(dogleg_rad(0.0, 0.0, kPi - 1e-7, 0.0), kPi - 1e-7, 1e-15);
  EXPECT_NEAR(dogleg_rad(kPi / 2, 0.0, kPi / 2, kPi - 1e-7), kPi - 1e-7, 1e-15);
  // AND it matches the plain angle between the tangent vectors elsewhere
  EXPECT_NEAR(
      dogleg_rad(0.4, 0.5, 1.1, 2.9),
      std::acos(std::sin(0.4) * std::sin(1.1) * std::cos(2.4) + std::cos(0.4) * std::cos(1.1)),
      1e-14);
}

TEST_F(MinimumCurvatureTest, ratio_factor_is_one_at_zero_and_continuous_at_the_series_switch) {
  EXPECT_EQ(ratio_factor(0.0), 1.0);
  const double below = std::nextafter(kRatioFactorSeriesBelowRad, 0.0);
  const double at = kRatioFactorSeriesBelowRad;
  EXPECT_NEAR(ratio_factor(below), ratio_factor(at), 1e-15);
  EXPECT_NEAR(ratio_factor(at), 1.0 + at * at / 12.0, 1e-16);
  EXPECT_NEAR(ratio_factor(1e-6), 1.0 + 1e-12 / 12.0, 1e-18);
  EXPECT_NEAR(ratio_factor(deg_to_rad(90.0)), 4.0 / kPi, 1e-15);  // 2/(pi/2) * tan(pi/4)
}

TEST_F(MinimumCurvatureTest, follows_a_near_u_turn_and_refuses_a_u_turn) {
  // GIVEN a vertical tie-on and a station 179.99 deg round in the same vertical plane
  const auto near = compute_trajectory({{30, 179.99, 90}}, with_tie_on(0, 0, 90));
  // THEN it is the semicircle-like arc: TVD = R sin b, east = R (1 - cos b)
  ASSERT_TRUE(near.ok()) << near.status().message();
  const double beta = deg_to_rad(179.99), radius = 30.0 / beta;
  EXPECT_NEAR(near->at(0).tvd, radius * std::sin(beta), 1e-9);
  EXPECT_NEAR(near->at(0).east, radius * (1.0 - std::cos(beta)), 1e-9);
  EXPECT_NEAR(near->at(0).north, 0.0, 1e-9);
  // WHEN the second tangent is exactly opposite the first
  const auto u_turn = compute_trajectory({{30, 180, 0}}, with_tie_on(0, 0, 0));
  // THEN it is refused: the arc's plane is undefined
  ASSERT_FALSE(u_turn.ok());
  EXPECT_EQ(u_turn.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(u_turn.status().message().find("U-turn"), std::string::npos);
  // AND so is a horizontal reversal (90/0 -> 90/180)
  EXPECT_FALSE(compute_trajectory({{30, 90, 180}}, with_tie_on(0, 90, 0)).ok());
}

TEST_F(MinimumCurvatureTest, places_the_first_station_at_the_origin_without_a_tie_on) {
  // GIVEN a survey that starts at 500 m, inclined, with no tie-on
  const auto points = run({{500, 10, 45}, {530, 12, 45}}, {});
  // THEN positions are relative to the first station
  EXPECT_EQ(points[0].tvd, 0.0);
  EXPECT_EQ(points[0].north, 0.0);
  EXPECT_EQ(points[0].east, 0.0);
  EXPECT_EQ(points[0].dogleg_deg, 0.0);
  EXPECT_EQ(points[0].dls, 0.0);
  EXPECT_NEAR(points[1].dogleg_deg, 2.0, 1e-12);
  EXPECT_GT(points[1].tvd, 29.0);
}

TEST_F(MinimumCurvatureTest, joins_the_first_station_to_the_tie_on) {
  // GIVEN a tie-on at 100 m, at N 5 / E -3, and a first station 30 m below it
  const auto points = run({{130, 3, 90}}, with_tie_on(100, 0, 0, 100, 5, -3));
  // THEN the first station is joined by an arc from the tie-on
  const double beta = deg_to_rad(3.0), radius = 30.0 / beta;
  EXPECT_NEAR(points[0].dogleg_deg, 3.0, 1e-12);
  EXPECT_NEAR(points[0].dls, 3.0, 1e-12);
  EXPECT_NEAR(points[0].tvd, 100.0 + radius * std::sin(beta), 1e-10);
  EXPECT_NEAR(points[0].east, -3.0 + radius * (1.0 - std::cos(beta)), 1e-10);
  EXPECT_NEAR(points[0].north, 5.0, 1e-12);
  // AND a station at the tie-on's own depth is refused
  const auto same = compute_trajectory({{100, 0, 0}}, with_tie_on(100, 0, 0));
  ASSERT_FALSE(same.ok());
  EXPECT_NE(same.status().message().find("does not increase (previous tie-on md 100)"),
            std::string::npos)
      << same.status().message();
}

TEST_F(MinimumCurvatureTest, refuses_bad_stations_and_continues_from_the_last_good_one) {
  // GIVEN a builder with two good stations
  auto builder = TrajectoryBuilder::create({});
  ASSERT_TRUE(builder.ok());
  ASSERT_TRUE(builder.value().add({100, 0, 0}).ok());
  ASSERT_TRUE(builder.value().add({130, 2, 90}).ok());
  // WHEN bad stations arrive
  const std::vector<std::pair<Station, std::string>> bad{
      {{kNan, 2, 90}, "md is not a number"},
      {{160, kNan, 90}, "inclination is not a number"},
      {{160, 2, kNan}, "azimuth is not a number"},
      {{160, -0.1, 90}, "inclination -0.1 deg is outside [0, 180]"},
      {{160, 180.1, 90}, "inclination 180.1 deg is outside [0, 180]"},
      {{160, 2, -1}, "azimuth -1 deg is outside [0, 360]"},
      {{160, 2, 360.5}, "azimuth 360.5 deg is outside [0, 360]"},
      {{130, 2, 90}, "md 130 does not increase (previous md 130)"},
      {{120, 2, 90}, "md 120 does not increase (previous md 130)"},
  };
  // THEN each is refused with a message naming the value
  for (const auto& [station, message] : bad) {
    const auto point = builder.value().add(station);
    ASSERT_FALSE(point.ok()) << message;
    EXPECT_EQ(point.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(point.status().message().find(message), std::string::npos)
        << point.status().message();
  }
  EXPECT_EQ(builder.value().accepted(), 2U);
  // AND the next good station is joined to the last good one, as if the bad ones never came
  const auto next = builder.value().add({160, 2, 90});
  const auto reference = compute_trajectory({{100, 0, 0}, {130, 2, 90}, {160, 2, 90}}, {});
  ASSERT_TRUE(next.ok());
  ASSERT_TRUE(reference.ok());
  EXPECT_EQ(next->tvd, reference->at(2).tvd);
  EXPECT_EQ(next->east, reference->at(2).east);
  EXPECT_EQ(next->dogleg_deg, 0.0);
}

TEST_F(MinimumCurvatureTest, names_the_refused_station_by_index) {
  const auto points = compute_trajectory({{0, 0, 0}, {30, 1, 0}, {20, 1, 0}}, {});
  ASSERT_FALSE(points.ok());
  EXPECT_EQ(points.status().message().rfind("station 2: ", 0), 0U) << points.status().message();
}

TEST_F(MinimumCurvatureTest, refuses_inconsistent_options) {
  TrajectoryOptions scale_without_grid;
  scale_without_grid.north.grid_scale_factor = 0.9996;
  EXPECT_FALSE(validate_options(scale_without_grid).ok());
  TrajectoryOptions zero_scale;
  zero_scale.north.output_north = NorthKind::kGrid;
  zero_scale.north.grid_scale_factor = 0.0;
  EXPECT_FALSE(validate_options(zero_scale).ok());
  TrajectoryOptions bad_course;
  bad_course.dls_course_length = -30.0;
  EXPECT_FALSE(validate_options(bad_course).ok());
  TrajectoryOptions bad_vs;
  bad_vs.vs_azimuth_deg = 400.0;
  EXPECT_FALSE(validate_options(bad_vs).ok());
  EXPECT_FALSE(validate_options(with_tie_on(0, 200, 0)).ok());
  EXPECT_FALSE(validate_options(with_tie_on(kNan, 0, 0)).ok());
  TrajectoryOptions bad_declination;
  bad_declination.north.declination_deg = kNan;
  EXPECT_FALSE(TrajectoryBuilder::create(bad_declination).ok());
  EXPECT_TRUE(validate_options({}).ok());
}

TEST_F(MinimumCurvatureTest, turns_magnetic_azimuths_into_true_and_grid_coordinates) {
  // GIVEN a straight hole at magnetic 94 deg, declination +6 (true 100), convergence 1.5
  TrajectoryOptions options = with_tie_on(0, 30, 94);
  options.north.station_north = NorthKind::kMagnetic;
  options.north.declination_deg = 6.0;
  options.north.convergence_deg = 1.5;
  for (NorthKind out : {NorthKind::kTrue, NorthKind::kGrid, NorthKind::kMagnetic}) {
    options.north.output_north = out;
    const double expected_azi = out == NorthKind::kTrue   ? 100.0
                                : out == NorthKind::kGrid ? 98.5
                                                          : 94.0;
    const auto points = run({{100, 30, 94}}, options);
    // THEN the azimuth and the coordinates are in the chosen north
    EXPECT_NEAR(points[0].azi_deg, expected_azi, 1e-12) << to_string(out);
    const double a = deg_to_rad(expected_azi), h = 100.0 * std::sin(deg_to_rad(30.0));
    EXPECT_NEAR(points[0].north, h * std::cos(a), 1e-10);
    EXPECT_NEAR(points[0].east, h * std::sin(a), 1e-10);
  }
  // AND the conversions follow docs/CONVENTIONS.md: true = magnetic + declination,
  // grid = true - convergence.
  NorthReference ref;
  ref.declination_deg = -4.0;
  EXPECT_NEAR(azimuth_to_true_deg(2.0, NorthKind::kMagnetic, ref), 358.0, 1e-12);
  ref.convergence_deg = 1.0;
  EXPECT_NEAR(azimuth_from_true_deg(0.5, NorthKind::kGrid, ref), 359.5, 1e-12);
}

TEST_F(MinimumCurvatureTest, scales_grid_north_and_east_but_not_depths_or_doglegs) {
  // GIVEN the same survey on true north and on grid north with a scale factor of 0.9996
  const std::vector<Station> stations{{100, 0, 0}, {400, 20, 60}, {700, 45, 75}};
  TrajectoryOptions local = with_tie_on(0, 0, 0, 0, 1000, 2000);
  TrajectoryOptions grid = local;
  grid.north.station_north = grid.north.output_north = NorthKind::kGrid;
  grid.north.grid_scale_factor = 0.9996;
  grid.vs_azimuth_deg = local.vs_azimuth_deg = 30.0;
  grid.origin_north = local.origin_north = 1000;
  grid.origin_east = local.origin_east = 2000;
  const auto a = run(stations, local), b = run(stations, grid);
  // THEN offsets from the tie-on scale; TVD, dogleg and DLS do not; VS and closure follow N/E
  for (std::size_t i = 0; i < stations.size(); ++i) {
    EXPECT_NEAR(b[i].north - 1000, 0.9996 * (a[i].north - 1000), 1e-9);
    EXPECT_NEAR(b[i].east - 2000, 0.9996 * (a[i].east - 2000), 1e-9);
    EXPECT_EQ(b[i].tvd, a[i].tvd);
    EXPECT_EQ(b[i].dogleg_deg, a[i].dogleg_deg);
    EXPECT_EQ(b[i].dls, a[i].dls);
    EXPECT_NEAR(b[i].vs, 0.9996 * a[i].vs, 1e-9);
    EXPECT_NEAR(b[i].closure_distance, 0.9996 * a[i].closure_distance, 1e-9);
  }
}

TEST_F(MinimumCurvatureTest, reports_vertical_section_and_closure_from_the_origin) {
  // GIVEN a straight hole towards 225 (south-west) and a section azimuth of 302.38
  TrajectoryOptions options = with_tie_on(0, 90, 225);
  options.vs_azimuth_deg = 302.38;
  const auto points = run({{100, 90, 225}}, options);
  const double n = 100 * std::cos(deg_to_rad(225.0)), e = 100 * std::sin(deg_to_rad(225.0));
  EXPECT_NEAR(points[0].vs, n * std::cos(deg_to_rad(302.38)) + e * std::sin(deg_to_rad(302.38)),
              1e-10);
  EXPECT_NEAR(points[0].closure_distance, 100.0, 1e-10);
  ASSERT_TRUE(points[0].closure_azimuth_deg.has_value());
  EXPECT_NEAR(*points[0].closure_azimuth_deg, 225.0, 1e-10);
}

TEST_F(MinimumCurvatureTest, gives_dogleg_severity_per_100_ft_or_a_chosen_course_length) {
  // GIVEN a 3 deg dogleg over 50 units
  TrajectoryOptions feet;
  feet.units = LengthUnit::kFeet;
  EXPECT_NEAR(run({{0, 0, 0}, {50, 3, 0}}, feet)[1].dls, 6.0, 1e-12);  // deg/100 ft
  EXPECT_NEAR(run({{0, 0, 0}, {50, 3, 0}}, {})[1].dls, 1.8, 1e-12);    // deg/30 m
  TrajectoryOptions per_10;
  per_10.dls_course_length = 10.0;
  EXPECT_NEAR(run({{0, 0, 0}, {50, 3, 0}}, per_10)[1].dls, 0.6, 1e-12);
}

TEST_F(MinimumCurvatureTest, parses_units_and_north_names) {
  EXPECT_EQ(*parse_length_unit("ft"), LengthUnit::kFeet);
  EXPECT_EQ(*parse_length_unit("m"), LengthUnit::kMetres);
  EXPECT_FALSE(parse_length_unit("yd").ok());
  EXPECT_EQ(*parse_north_kind("grid"), NorthKind::kGrid);
  EXPECT_EQ(*parse_north_kind("magnetic"), NorthKind::kMagnetic);
  EXPECT_FALSE(parse_north_kind("Grid").ok());
}

}  // namespace
}  // namespace mwd::core::survey
