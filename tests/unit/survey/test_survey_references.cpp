// The trajectory against published survey data nobody here wrote (tests/data/refs/mwd/,
// provenance in its README.md): every row of every file, at the README's tolerances.
// The largest errors are printed ("[ figures  ]") for docs/SURVEY.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/core/survey/trajectory.hpp"
#include "mwd/test/csv_table.hpp"

namespace mwd::core::survey {
namespace {

using Table = mwd::test::CsvTable;

// A reference file of tests/data/refs/mwd/.
Table load(const std::string& file) {
  return mwd::test::load_csv(std::string(MWD_REFS_DIR) + "/mwd/" + file);
}

std::vector<Station> stations_of(const Table& table, const std::string& md, const std::string& azi,
                                 std::size_t first = 0) {
  std::vector<Station> stations;
  for (std::size_t r = first; r < table.rows.size(); ++r) {
    stations.push_back({table.number(r, md), table.number(r, "inc_deg"), table.number(r, azi)});
  }
  return stations;
}

struct MaxError {
  double value = 0.0;
  double md = 0.0;
  void update(double error, double at_md) {
    if (std::fabs(error) > value) {
      value = std::fabs(error);
      md = at_md;
    }
  }
};

void print_figure(const std::string& file, const std::string& what, const MaxError& error) {
  std::cout << "[ figures  ] " << file << " " << what << " max error " << error.value << " (md "
            << error.md << ")\n";
}

// --- ISCWSA clearance set: 12 wells, published TVD/N/E in the platform frame -------------------

class ClearanceWellpathTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ClearanceWellpathTest, matches_published_tvd_north_east_within_6_mm) {
  // GIVEN a well of the ISCWSA clearance set (grid azimuths, convergence 0 at the slot), tied
  // on at its first published row (the slot, or the sidetrack's kick-off at MD 900)
  const Table table = load(GetParam());
  ASSERT_GT(table.rows.size(), 40U);
  TrajectoryOptions options;
  options.north.station_north = options.north.output_north = NorthKind::kGrid;
  options.tie_on =
      TieOn{table.number(0, "md_m"),  table.number(0, "inc_deg"), table.number(0, "azi_grid_deg"),
            table.number(0, "tvd_m"), table.number(0, "north_m"), table.number(0, "east_m")};
  // WHEN the rest of its stations are computed
  const auto points = compute_trajectory(stations_of(table, "md_m", "azi_grid_deg", 1), options);
  ASSERT_TRUE(points.ok()) << points.status().message();
  ASSERT_EQ(points->size(), table.rows.size() - 1);
  // THEN every row's TVD, north and east match the published ones within 0.006 m
  MaxError tvd, north, east, dls;
  for (std::size_t i = 0; i < points->size(); ++i) {
    const auto& p = points->at(i);
    const std::size_t r = i + 1;
    EXPECT_NEAR(p.tvd, table.number(r, "tvd_m"), 0.006) << "md " << p.md;
    EXPECT_NEAR(p.north, table.number(r, "north_m"), 0.006) << "md " << p.md;
    EXPECT_NEAR(p.east, table.number(r, "east_m"), 0.006) << "md " << p.md;
    // the derived DLS column is printed to 4 decimals
    EXPECT_NEAR(p.dls, table.number(r, "dls_deg_per_30m_derived"), 0.00006) << "md " << p.md;
    tvd.update(p.tvd - table.number(r, "tvd_m"), p.md);
    north.update(p.north - table.number(r, "north_m"), p.md);
    east.update(p.east - table.number(r, "east_m"), p.md);
    dls.update(p.dls - table.number(r, "dls_deg_per_30m_derived"), p.md);
  }
  print_figure(GetParam(), "tvd_m", tvd);
  print_figure(GetParam(), "north_m", north);
  print_figure(GetParam(), "east_m", east);
  print_figure(GetParam(), "dls_derived", dls);
}

INSTANTIATE_TEST_SUITE_P(
    IscwsaClearanceSet, ClearanceWellpathTest,
    ::testing::Values("iscwsa_clearance_ref.csv", "iscwsa_clearance_offset01.csv",
                      "iscwsa_clearance_offset02.csv", "iscwsa_clearance_offset03.csv",
                      "iscwsa_clearance_offset04.csv", "iscwsa_clearance_offset05.csv",
                      "iscwsa_clearance_offset06.csv", "iscwsa_clearance_offset07.csv",
                      "iscwsa_clearance_offset08.csv", "iscwsa_clearance_offset09.csv",
                      "iscwsa_clearance_offset10.csv", "iscwsa_clearance_offset11.csv"),
    [](const ::testing::TestParamInfo<std::string>& param_info) {
      return param_info.param.substr(17, param_info.param.size() - 21);  // "ref", "offset01", ...
    });

// --- ISCWSA error-model test wells 1 (m) and 2 (ft): published TVD -----------------------------

class IscwsaTestWellTest : public ::testing::Test {
 protected:
  void check(const std::string& file, LengthUnit units, const std::string& unit, double tvd_tol,
             double dls_tol) {
    // GIVEN the test well's stations from MD 0 (no tie-on: the first station is the origin)
    const Table table = load(file);
    const std::string md = "md_" + unit;
    TrajectoryOptions options;
    options.units = units;
    // WHEN computed
    const auto points = compute_trajectory(stations_of(table, md, "azi_true_deg"), options);
    ASSERT_TRUE(points.ok()) << points.status().message();
    ASSERT_EQ(points->size(), table.rows.size());
    // THEN the published TVD matches within the tolerance; the derived columns (minimum
    // curvature, printed to 4 decimals) within their rounding
    MaxError tvd, north, east, dls;
    const std::string dls_column =
        units == LengthUnit::kFeet ? "dls_deg_per_100ft_derived" : "dls_deg_per_30m_derived";
    for (std::size_t r = 0; r < points->size(); ++r) {
      const auto& p = points->at(r);
      EXPECT_NEAR(p.tvd, table.number(r, "tvd_" + unit + "_published"), tvd_tol) << "md " << p.md;
      EXPECT_NEAR(p.north, table.number(r, "north_" + unit + "_mincurve_derived"), 0.0002);
      EXPECT_NEAR(p.east, table.number(r, "east_" + unit + "_mincurve_derived"), 0.0002);
      EXPECT_NEAR(p.dls, table.number(r, dls_column), dls_tol) << "md " << p.md;
      tvd.update(p.tvd - table.number(r, "tvd_" + unit + "_published"), p.md);
      north.update(p.north - table.number(r, "north_" + unit + "_mincurve_derived"), p.md);
      east.update(p.east - table.number(r, "east_" + unit + "_mincurve_derived"), p.md);
      dls.update(p.dls - table.number(r, dls_column), p.md);
    }
    print_figure(file, "tvd_published", tvd);
    print_figure(file, "north_derived", north);
    print_figure(file, "east_derived", east);
    print_figure(file, "dls_derived", dls);
  }
};

TEST_F(IscwsaTestWellTest, well_1_matches_published_tvd_within_6_mm) {
  // its angles are whole numbers, so the derived DLS is reproduced to its 4 decimals
  check("iscwsa_errmodel_well1_path.csv", LengthUnit::kMetres, "m", 0.006, 0.00006);
}

TEST_F(IscwsaTestWellTest, well_2_in_feet_matches_published_tvd_within_0_05_ft) {
  // its angles are printed to 0.01 deg while the derived DLS came from the workbook's unrounded
  // ones: 0.0002 deg/100 ft apart at most (rounding 0.005 deg over 100 ft could give 0.01)
  check("iscwsa_errmodel_well2_path.csv", LengthUnit::kFeet, "ft", 0.05, 0.0005);
}

// --- A vendor wellpath report: published DLS and vertical section on 302.38 deg ---------------

class VendorReportTest : public ::testing::Test {};

TEST_F(VendorReportTest, matches_published_dls_and_vertical_section_on_trusted_rows) {
  // GIVEN the report's stations (all rows: the untrusted ones are at the end)
  const Table table = load("vendor_wellpath_report_302az.csv");
  TrajectoryOptions options;
  options.vs_azimuth_deg = 302.38;
  // WHEN computed with the section on 302.38 deg
  const auto points = compute_trajectory(stations_of(table, "md_m", "azi_deg"), options);
  ASSERT_TRUE(points.ok()) << points.status().message();
  // THEN on every trusted row TVD, N, E and VS match within 0.05 m and DLS within 0.011 deg/30 m
  MaxError tvd, north, east, vs, dls;
  std::size_t trusted = 0;
  for (std::size_t r = 0; r < points->size(); ++r) {
    if (table.rows[r].at(table.column("trusted")) != "yes") continue;
    ++trusted;
    const auto& p = points->at(r);
    EXPECT_NEAR(p.tvd, table.number(r, "tvd_m"), 0.05) << "md " << p.md;
    EXPECT_NEAR(p.north, table.number(r, "north_m"), 0.05) << "md " << p.md;
    EXPECT_NEAR(p.east, table.number(r, "east_m"), 0.05) << "md " << p.md;
    EXPECT_NEAR(p.vs, table.number(r, "vs_m_az302.38"), 0.05) << "md " << p.md;
    EXPECT_NEAR(p.dls, table.number(r, "dls_deg_per_30m"), 0.011) << "md " << p.md;
    tvd.update(p.tvd - table.number(r, "tvd_m"), p.md);
    north.update(p.north - table.number(r, "north_m"), p.md);
    east.update(p.east - table.number(r, "east_m"), p.md);
    vs.update(p.vs - table.number(r, "vs_m_az302.38"), p.md);
    dls.update(p.dls - table.number(r, "dls_deg_per_30m"), p.md);
  }
  EXPECT_EQ(trusted, table.rows.size() - 3);
  const std::string file = "vendor_wellpath_report_302az.csv";
  print_figure(file, "tvd_m", tvd);
  print_figure(file, "north_m", north);
  print_figure(file, "east_m", east);
  print_figure(file, "vs_m", vs);
  print_figure(file, "dls", dls);
}

// --- wellpathpy's well 9: feet, DLS per 100 ft, grid coordinates in metres with a scale factor

class Well9Test : public ::testing::Test {};

TEST_F(Well9Test, matches_tvd_dls_and_scaled_grid_coordinates_within_1e_6) {
  // GIVEN well 9: MD and TVD in ft, grid azimuths, northing/easting in metres on a grid whose
  // scale factor is 0.99975273
  const Table table = load("wellpathpy_well9_ft.csv");
  TrajectoryOptions options;
  options.units = LengthUnit::kFeet;
  options.north.station_north = options.north.output_north = NorthKind::kGrid;
  options.north.grid_scale_factor = 0.99975273;
  // WHEN computed in feet on grid north
  const auto points = compute_trajectory(stations_of(table, "md_ft", "azi_grid_deg"), options);
  ASSERT_TRUE(points.ok()) << points.status().message();
  ASSERT_EQ(points->size(), 121U);
  // THEN TVD (ft) and DLS (deg/100 ft) match within 1e-6, and the grid offsets (ft, scaled)
  // times 0.3048 match the published northing and easting offsets within 1e-6 m
  constexpr double kMetresPerFoot = 0.3048;
  const double northing0 = table.number(0, "northing_m"), easting0 = table.number(0, "easting_m");
  MaxError tvd, dls, north, east;
  for (std::size_t r = 0; r < points->size(); ++r) {
    const auto& p = points->at(r);
    const double northing = northing0 + p.north * kMetresPerFoot;
    const double easting = easting0 + p.east * kMetresPerFoot;
    EXPECT_NEAR(p.tvd, table.number(r, "tvd_ft"), 1e-6) << "md " << p.md;
    EXPECT_NEAR(p.dls, table.number(r, "dls_deg_per_100ft"), 1e-6) << "md " << p.md;
    EXPECT_NEAR(northing, table.number(r, "northing_m"), 1e-6) << "md " << p.md;
    EXPECT_NEAR(easting, table.number(r, "easting_m"), 1e-6) << "md " << p.md;
    tvd.update(p.tvd - table.number(r, "tvd_ft"), p.md);
    dls.update(p.dls - table.number(r, "dls_deg_per_100ft"), p.md);
    north.update(northing - table.number(r, "northing_m"), p.md);
    east.update(easting - table.number(r, "easting_m"), p.md);
  }
  const std::string file = "wellpathpy_well9_ft.csv";
  print_figure(file, "tvd_ft", tvd);
  print_figure(file, "dls_per_100ft", dls);
  print_figure(file, "northing_m", north);
  print_figure(file, "easting_m", east);
}

}  // namespace
}  // namespace mwd::core::survey
