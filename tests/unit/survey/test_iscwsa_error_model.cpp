// The ISCWSA MWD error model against ISCWSA's own published results for example well #1
// (tests/data/refs/iscwsa/, provenance in tests/data/refs/README.md), with the terms of the
// table the tool installs (deploy/iscwsa/model_terms.csv): every error source at every
// validation depth and the total at every station, for Rev 4, Rev 5.04 and Rev 5.10, within
// 1 % or 1e-3 m^2, whichever is larger. A published source the model lacks is a failure.
// The largest deviations are printed ("[ figures  ]") for docs/SURVEY.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/common/csv.hpp"
#include "mwd/common/error_model_file.hpp"
#include "mwd/core/survey/error_model.hpp"
#include "mwd/test/csv_table.hpp"

namespace mwd::core::survey {
namespace {

using Table = test::CsvTable;

Table load(const std::string& file) {
  return test::load_csv(std::string(MWD_REFS_DIR) + "/iscwsa/" + file);
}

struct Well {
  std::vector<UncertaintyStation> stations;
  std::map<double, std::size_t> index_of_md;
};

Well well_one() {
  const Table path = load("wellpath_iscwsa1.csv");
  Well well;
  for (std::size_t i = 0; i < path.rows.size(); ++i) {
    well.stations.push_back(
        {path.number(i, "md"), path.number(i, "inc_deg"), path.number(i, "azi_deg")});
    well.index_of_md[path.number(i, "md")] = i;
  }
  return well;
}

UncertaintyField field_of(const Table& wells, std::size_t row) {
  return {wells.number(row, "G_ms2"), wells.number(row, "Btotal_nT"), wells.number(row, "dip_deg"),
          wells.number(row, "declination_deg")};
}

const char* const kElements[6] = {"NN", "EE", "VV", "NE", "NV", "EV"};

double element(const Eigen::Matrix3d& c, int i) {
  const int rows[6] = {0, 1, 2, 0, 0, 1};
  const int cols[6] = {0, 1, 2, 1, 2, 2};
  return c(rows[i], cols[i]);
}

struct Worst {
  double deviation_m2 = 0.0;
  std::string where;
  void update(double ours, double published, const std::string& at) {
    const double d = std::abs(ours - published);
    if (d > deviation_m2) {
      deviation_m2 = d;
      where = at;
    }
  }
};

void expect_close(const Eigen::Matrix3d& ours, const Table& table, std::size_t row,
                  const std::string& prefix, const std::string& where, Worst& worst) {
  for (int i = 0; i < 6; ++i) {
    const double published = table.number(row, prefix + kElements[i]);
    const double tolerance = std::max(1.0e-3, 0.01 * std::abs(published));
    EXPECT_NEAR(element(ours, i), published, tolerance) << where << " " << kElements[i];
    worst.update(element(ours, i), published, where + " " + kElements[i]);
  }
}

class IscwsaWellOne : public ::testing::TestWithParam<std::string> {};

TEST_P(IscwsaWellOne, EveryPublishedSourceAndTotalMatches) {
  // GIVEN well #1, its published field and the installed terms of this revision
  const std::string revision = GetParam();
  const Well well = well_one();
  const Table wells = load("wells.csv");
  std::size_t well_row = wells.rows.size();
  for (std::size_t i = 0; i < wells.rows.size(); ++i) {
    if (wells.cell(i, "model_rev") == revision) well_row = i;
  }
  ASSERT_LT(well_row, wells.rows.size()) << revision;
  ASSERT_EQ(well.stations.size(), static_cast<std::size_t>(wells.number(well_row, "n_stations")));
  auto models = common::load_error_models(MWD_ERROR_MODELS_FILE);
  ASSERT_TRUE(models.ok()) << models.status().message();
  auto model = common::find_error_model(*models, revision);
  ASSERT_TRUE(model.ok()) << model.status().message();

  // WHEN the uncertainty of every station is computed
  auto result = survey_uncertainty(well.stations, field_of(wells, well_row), *model);
  ASSERT_TRUE(result.ok()) << result.status().message();

  // THEN every source at every validation depth matches the workbook's own values
  const Table validation = load("validation_iscwsa1.csv");
  Worst worst_source, worst_total;
  std::size_t sources = 0, totals = 0;
  for (std::size_t row = 0; row < validation.rows.size(); ++row) {
    if (validation.cell(row, "model_rev") != revision) continue;
    const double md = validation.number(row, "md");
    const std::string source = validation.cell(row, "source");
    ASSERT_EQ(well.index_of_md.count(md), 1u) << md;
    const std::size_t station = well.index_of_md.at(md);
    const std::string where = revision + " " + source + " at " + validation.cell(row, "md");
    if (source == "Totals" || source == "TOTAL") {
      expect_close(result->total[station], validation, row, "calc_", where, worst_total);
      ++totals;
      continue;
    }
    const auto term = std::find(result->term_codes.begin(), result->term_codes.end(), source);
    if (term == result->term_codes.end()) {
      ADD_FAILURE() << where << ": the model has no such term";
      continue;
    }
    const auto t = static_cast<std::size_t>(term - result->term_codes.begin());
    expect_close(result->per_term[t][station], validation, row, "calc_", where, worst_source);
    ++sources;
  }
  // AND the model has no term the workbook does not publish
  std::istringstream published_sources(wells.cell(well_row, "validation_sources"));
  std::vector<std::string> published{std::istream_iterator<std::string>(published_sources), {}};
  for (const auto& code : result->term_codes) {
    EXPECT_NE(std::find(published.begin(), published.end(), code), published.end()) << code;
  }
  // AND the total matches at every station
  const Table station_totals = load("totals_iscwsa1.csv");
  std::size_t stations = 0;
  for (std::size_t row = 0; row < station_totals.rows.size(); ++row) {
    if (station_totals.cell(row, "model_rev") != revision) continue;
    const double md = station_totals.number(row, "md");
    ASSERT_EQ(well.index_of_md.count(md), 1u) << md;
    expect_close(result->total[well.index_of_md.at(md)], station_totals, row, "",
                 revision + " total at " + station_totals.cell(row, "md"), worst_total);
    ++stations;
  }
  EXPECT_EQ(sources, model->terms.size() * 4);
  EXPECT_EQ(totals, 4u);
  EXPECT_EQ(stations, well.stations.size());
  std::cout << "[ figures  ] " << revision << ": " << sources << " source values, " << totals
            << " validation totals, " << stations << " station totals; largest deviation "
            << worst_source.deviation_m2 << " m^2 (" << worst_source.where << "), totals "
            << worst_total.deviation_m2 << " m^2 (" << worst_total.where << ")\n";
}

INSTANTIATE_TEST_SUITE_P(Revisions, IscwsaWellOne,
                         ::testing::Values("MWD Rev4", "MWD Rev5.04", "MWD Rev5.10"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param.substr(4);
                           name.erase(std::remove(name.begin(), name.end(), '.'), name.end());
                           return name;
                         });

}  // namespace
}  // namespace mwd::core::survey
