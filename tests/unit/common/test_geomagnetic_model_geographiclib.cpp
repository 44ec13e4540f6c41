// An independent check of the geomagnetic evaluation: GeographicLib's MagneticModel (its own
// geodetic conversion and Clenshaw summation) fed the same coefficients, over whole grids.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>
#include <GeographicLib/MagneticModel.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "mwd/common/geomagnetic_model.hpp"

namespace mwd::common {
namespace {

// GeographicLib's model format: a text header NAME.wmm and little-endian binary coefficients
// NAME.wmm.cof (an 8-character id, then per set N, M as int32 and the C and S coefficients
// column-major, m = 0 excluded from S). Set 0 is the main field, set 1 its rate per year.
void write_geographiclib_model(const core::GeomagneticCoefficients& model,
                               const std::filesystem::path& dir, const std::string& name) {
  const std::string id = "MWDTEST" + std::to_string(model.degree % 10);
  std::ofstream header(dir / (name + ".wmm"));
  header << "WMMF-1\nName " << name << "\nRadius 6371200\nNumModels 1\nEpoch " << model.epoch_year
         << "\nDeltaEpoch " << (model.valid_until_year - model.valid_from_year) << "\nMinTime "
         << model.valid_from_year << "\nMaxTime " << model.valid_until_year
         << "\nMinHeight -10000\nMaxHeight 1000000\nNormalization Schmidt\nByteOrder Little\nID "
         << id << "\n";
  std::ofstream cof(dir / (name + ".wmm.cof"), std::ios::binary);
  cof.write(id.data(), 8);
  const int n_max = model.degree;
  const auto put = [&](double value) { cof.write(reinterpret_cast<const char*>(&value), 8); };
  const auto put_set = [&](const std::vector<double>& g, const std::vector<double>& h) {
    const std::int32_t nm[2] = {n_max, n_max};
    cof.write(reinterpret_cast<const char*>(nm), sizeof nm);
    for (int m = 0; m <= n_max; ++m) {
      for (int n = m; n <= n_max; ++n) put(n == 0 ? 0.0 : g[core::geomagnetic_index(n, m)]);
    }
    for (int m = 1; m <= n_max; ++m) {
      for (int n = m; n <= n_max; ++n) put(h[core::geomagnetic_index(n, m)]);
    }
  };
  put_set(model.g_nT, model.h_nT);
  put_set(model.g_dot_nT_per_year, model.h_dot_nT_per_year);
}

class GeographicLibCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(GeographicLibCheck, components_agree_over_a_global_grid_of_positions_heights_and_dates) {
  // GIVEN a built-in model and GeographicLib's MagneticModel loaded with its coefficients
  const auto model = builtin_geomagnetic_model(GetParam());
  ASSERT_TRUE(model.ok());
  char dir_template[] = "/tmp/mwd-geographiclib-XXXXXX";
  ASSERT_NE(::mkdtemp(dir_template), nullptr);
  const std::filesystem::path dir(dir_template);
  write_geographiclib_model(*model, dir, GetParam());
  const GeographicLib::MagneticModel reference(GetParam(), dir.string());
  ASSERT_EQ(reference.Degree(), 12);

  double worst_nT = 0.0, worst_deg = 0.0;
  int points = 0;
  const double span = model->valid_until_year - model->valid_from_year;
  for (double date :
       {model->valid_from_year, model->valid_from_year + 0.37 * span, model->valid_until_year}) {
    for (double height_km : {-5.0, 0.0, 3.2, 100.0, 850.0}) {
      for (double lat = -90.0; lat <= 90.0; lat += 7.5) {
        for (double lon = -180.0; lon <= 180.0; lon += 15.0) {
          // WHEN both evaluate the same point
          const auto field = core::evaluate_geomagnetic_field(*model, {lat, lon, height_km}, date);
          ASSERT_TRUE(field.ok()) << field.status().message();
          double east = 0, north = 0, up = 0;
          reference(date, lat, lon, height_km * 1000.0, east, north, up);
          double h = 0, f = 0, d = 0, i = 0;
          GeographicLib::MagneticModel::FieldComponents(east, north, up, h, f, d, i);
          // THEN components agree to a micro-nanotesla scale, angles to 1e-6 degree (away from
          // the poles, where the horizontal direction depends on each library's meridian)
          const std::pair<double, double> nT[] = {{field->north_nT, north},
                                                  {field->east_nT, east},
                                                  {field->down_nT, -up},
                                                  {field->total_nT, f}};
          for (const auto& [got, want] : nT) {
            ASSERT_NEAR(got, want, 1e-3) << lat << " " << lon << " " << height_km << " " << date;
            worst_nT = std::max(worst_nT, std::abs(got - want));
          }
          ASSERT_NEAR(field->inclination_deg, i, 1e-6);
          worst_deg = std::max(worst_deg, std::abs(field->inclination_deg - i));
          if (std::abs(lat) < 90.0) {
            ASSERT_NEAR(field->declination_deg, d, 1e-6) << lat << " " << lon;
            worst_deg = std::max(worst_deg, std::abs(field->declination_deg - d));
          }
          ++points;
        }
      }
    }
  }
  std::filesystem::remove_all(dir);
  std::cout << GetParam() << " against GeographicLib at " << points << " points: worst " << worst_nT
            << " nT, " << worst_deg << " deg\n";
}

INSTANTIATE_TEST_SUITE_P(BuiltInModels, GeographicLibCheck,
                         ::testing::Values("wmm2025", "wmm2020"));

}  // namespace
}  // namespace mwd::common
