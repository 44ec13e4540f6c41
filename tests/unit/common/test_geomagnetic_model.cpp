// The built-in WMM models against NOAA's published test values, and the .COF reader's errors.
#include "mwd/common/geomagnetic_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "mwd/common/csv.hpp"

namespace mwd::common {
namespace {

struct TestPoint {
  std::map<std::string, double> values;
  std::string model;
};

std::vector<TestPoint> read_report_table() {
  std::ifstream in(std::string(MWD_REFS_DIR) + "/wmm/wmm2025_report_table.csv");
  EXPECT_TRUE(in) << "reference table missing";
  CsvReader reader(in);
  std::vector<TestPoint> points;
  const auto header = reader.next();
  if (!header) return points;
  while (auto record = reader.next()) {
    TestPoint point;
    for (std::size_t i = 0; i < header->fields.size(); ++i) {
      if (header->fields[i] == "model") {
        point.model = record->fields.at(i);
      } else {
        point.values[header->fields[i]] = *parse_csv_number(record->fields.at(i));
      }
    }
    points.push_back(point);
  }
  return points;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(GeomagneticModelTest, wmm2025_matches_every_published_test_point) {
  // GIVEN the WMM2025 report's test points and the built-in WMM2025
  const auto points = read_report_table();
  ASSERT_EQ(points.size(), 12U);
  const auto model = builtin_geomagnetic_model("wmm2025");
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(model->name, "WMM-2025");
  EXPECT_EQ(model->degree, 12);
  double worst_nT = 0.0, worst_deg = 0.0;
  for (const TestPoint& point : points) {
    const auto& v = point.values;
    EXPECT_EQ(point.model, "WMM2025");
    // WHEN evaluated at each point
    const auto field = core::evaluate_geomagnetic_field(
        *model, {v.at("lat_deg"), v.at("lon_deg"), v.at("height_km")}, v.at("decimal_year"));
    ASSERT_TRUE(field.ok()) << field.status().message();
    // THEN X, Y, Z, H, F within 0.3 nT and I, D within 0.01 degree (the table's rounding)
    const std::pair<double, double> nT[] = {{field->north_nT, v.at("X_nT")},
                                            {field->east_nT, v.at("Y_nT")},
                                            {field->down_nT, v.at("Z_nT")},
                                            {field->horizontal_nT, v.at("H_nT")},
                                            {field->total_nT, v.at("F_nT")}};
    for (const auto& [got, want] : nT) {
      EXPECT_NEAR(got, want, 0.3) << v.at("decimal_year") << " " << v.at("lat_deg");
      worst_nT = std::max(worst_nT, std::abs(got - want));
    }
    for (const auto& [got, want] : {std::pair{field->inclination_deg, v.at("I_deg")},
                                    std::pair{field->declination_deg, v.at("D_deg")}}) {
      EXPECT_NEAR(got, want, 0.01) << v.at("decimal_year") << " " << v.at("lat_deg");
      worst_deg = std::max(worst_deg, std::abs(got - want));
    }
    // AND grid variation where NOAA defines it: D - lon north of 55, D + lon south of -55
    if (std::abs(v.at("lat_deg")) >= 55.0) {
      ASSERT_TRUE(field->grid_variation_deg.has_value());
      const double lon = v.at("lon_deg") > 180.0 ? v.at("lon_deg") - 360.0 : v.at("lon_deg");
      const double gv = v.at("lat_deg") > 0 ? v.at("D_deg") - lon : v.at("D_deg") + lon;
      EXPECT_NEAR(*field->grid_variation_deg, gv, 0.01);
    } else {
      EXPECT_FALSE(field->grid_variation_deg.has_value());
    }
  }
  std::cout << "WMM2025 test points: worst " << worst_nT << " nT, " << worst_deg << " deg\n";
}

TEST(GeomagneticModelTest, wmm2020_is_built_in_with_its_own_window) {
  // GIVEN the built-in WMM2020
  const auto model = builtin_geomagnetic_model("wmm2020");
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(model->name, "WMM-2020");
  EXPECT_DOUBLE_EQ(model->epoch_year, 2020.0);
  EXPECT_DOUBLE_EQ(model->valid_until_year, 2025.0);
  EXPECT_DOUBLE_EQ(model->g_nT[core::geomagnetic_index(1, 0)], -29404.5);
  EXPECT_DOUBLE_EQ(model->h_dot_nT_per_year[core::geomagnetic_index(1, 1)], -25.1);
  // THEN it evaluates in its window, refuses dates after it, and at 2025.0 meets WMM2025
  // within the models' stated accuracy (their difference is the secular-variation forecast's
  // error, some tens of nT)
  const auto wmm2025 = builtin_geomagnetic_model("wmm2025");
  const auto at_end = core::evaluate_geomagnetic_field(*model, {45.0, -75.0, 0.0}, 2025.0);
  const auto at_start = core::evaluate_geomagnetic_field(*wmm2025, {45.0, -75.0, 0.0}, 2025.0);
  ASSERT_TRUE(at_end.ok() && at_start.ok());
  EXPECT_NEAR(at_end->total_nT, at_start->total_nT, 150.0);
  EXPECT_NEAR(at_end->declination_deg, at_start->declination_deg, 0.5);
  const auto late = core::evaluate_geomagnetic_field(*model, {45.0, -75.0, 0.0}, 2025.5);
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.status().message(),
            "date 2025.5 is outside WMM-2020's validity window 2020 to 2025");
  EXPECT_EQ(builtin_geomagnetic_model("igrf14").status().message(),
            "unknown geomagnetic model 'igrf14' (known: wmm2025, wmm2020)");
}

TEST(GeomagneticModelTest, installed_files_equal_the_built_in_models) {
  // GIVEN deploy/wmm/WMM2025.COF read at run time, THEN the same coefficients as built in
  const auto file = load_cof_file(std::string(MWD_SOURCE_DIR) + "/deploy/wmm/WMM2025.COF");
  ASSERT_TRUE(file.ok()) << file.status().message();
  const auto builtin = builtin_geomagnetic_model("wmm2025");
  EXPECT_EQ(file->g_nT, builtin->g_nT);
  EXPECT_EQ(file->h_dot_nT_per_year, builtin->h_dot_nT_per_year);
  EXPECT_EQ(file->name, builtin->name);
}

TEST(GeomagneticModelTest, poles_date_line_and_heights_with_the_real_model) {
  const auto model = builtin_geomagnetic_model("wmm2025");
  // GIVEN both poles, the date line and the model's height range
  for (double lat : {90.0, -90.0}) {
    const auto pole = core::evaluate_geomagnetic_field(*model, {lat, 0.0, 0.0}, 2026.0);
    const auto near = core::evaluate_geomagnetic_field(
        *model, {lat > 0 ? lat - 1e-8 : lat + 1e-8, 0.0, 0.0}, 2026.0);
    ASSERT_TRUE(pole.ok() && near.ok());
    // THEN the pole is the limit of its neighbourhood
    EXPECT_NEAR(pole->north_nT, near->north_nT, 0.01);
    EXPECT_NEAR(pole->east_nT, near->east_nT, 0.01);
    EXPECT_NEAR(pole->down_nT, near->down_nT, 0.01);
  }
  const auto west = core::evaluate_geomagnetic_field(*model, {-40.0, 180.0, 0.0}, 2026.0);
  const auto east = core::evaluate_geomagnetic_field(*model, {-40.0, -180.0, 0.0}, 2026.0);
  ASSERT_TRUE(west.ok() && east.ok());
  EXPECT_NEAR(west->total_nT, east->total_nT, 1e-6);
  EXPECT_NEAR(west->declination_deg, east->declination_deg, 1e-9);
  // AND the field weakens steadily with height
  double previous = INFINITY;
  for (double height_km : {-10.0, 0.0, 5.0, 100.0, 850.0}) {
    const auto field = core::evaluate_geomagnetic_field(*model, {30.0, 10.0, height_km}, 2026.0);
    ASSERT_TRUE(field.ok()) << height_km;
    EXPECT_LT(field->total_nT, previous);
    previous = field->total_nT;
  }
}

std::string cof_with(const std::string& replace_line, const std::string& with) {
  std::string text = read_file(std::string(MWD_SOURCE_DIR) + "/deploy/wmm/WMM2025.COF");
  const auto at = text.find(replace_line);
  EXPECT_NE(at, std::string::npos) << replace_line;
  return text.replace(at, replace_line.size(), with);
}

TEST(GeomagneticModelTest, malformed_files_give_clear_errors) {
  const std::string first = "  1  0  -29351.8       0.0       12.0        0.0";
  const std::string last = " 12 12      -0.7       0.2       -0.1       -0.1\n";
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {"",
       "t.cof:0: unknown format: expected a WMM .COF header 'epoch name release-date' "
       "(e.g. '2025.0 WMM-2025 11/13/2024')"},
      {"n,m,g,h\n1,0,1,2\n",
       "t.cof:1: unknown format: expected a WMM .COF header 'epoch name "
       "release-date' (e.g. '2025.0 WMM-2025 11/13/2024')"},
      {cof_with(first, "  1  0  -29351.8       0.0       12.0"),
       "t.cof:2: expected 'n m g h g_dot h_dot' (six numbers), got '  1  0  -29351.8       0.0  "
       "     12.0'"},
      {cof_with(first, "  1  0  -29351.8       abc       12.0        0.0"),
       "t.cof:2: expected 'n m g h g_dot h_dot' (six numbers), got '  1  0  -29351.8       abc  "
       "     12.0        0.0'"},
      {cof_with(first, "  1  2  -29351.8       0.0       12.0        0.0"),
       "t.cof:2: degree 1 order 2 is out of range (1 <= n <= 16, m <= n)"},
      {cof_with(last, ""), "t.cof:91: missing degree 12 order 12 (the model has degree 12)"},
      {cof_with(last, last + last), "t.cof:92: degree 12 order 12 given twice (first on line 91)"},
      {"    2025.0            WMM-2025        11/13/2024\n9999999999\n",
       "t.cof:2: no coefficients"},
  };
  for (const auto& c : cases) {
    // GIVEN a damaged file, WHEN parsed, THEN a parse error that names the line and the fault
    const auto model = parse_cof(c.text, "t.cof");
    ASSERT_FALSE(model.ok()) << c.message;
    EXPECT_EQ(model.status().code(), core::StatusCode::kParseError);
    EXPECT_EQ(model.status().message(), c.message);
  }
  // AND a file that cannot be read is an I/O error naming it
  const auto missing = load_cof_file("/nonexistent/WMM.COF");
  EXPECT_EQ(missing.status().code(), core::StatusCode::kIoError);
  EXPECT_EQ(missing.status().message(),
            "cannot open geomagnetic model file '/nonexistent/WMM.COF': No such file or directory");
}

TEST(GeomagneticModelTest, a_lower_degree_file_without_terminator_is_read) {
  // GIVEN a dipole-only file with no line of 9s
  const auto model =
      parse_cof("2025.0 DIPOLE 01/01/2025\n 1 0 -30000 0 0 0\n 1 1 -1500 4500 0 0\n", "dipole.cof");
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(model->degree, 1);
  EXPECT_DOUBLE_EQ(model->h_nT[core::geomagnetic_index(1, 1)], 4500.0);
  EXPECT_DOUBLE_EQ(model->valid_until_year, 2030.0);
}

}  // namespace
}  // namespace mwd::common
