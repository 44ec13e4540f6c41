// The site reference: a built-in WMM at the site on a date, against NOAA's published test
// points; typed values overriding the model's one by one; the validity window; the per-day
// cache.
#include "mwd/common/site_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "mwd/common/csv.hpp"
#include "mwd/common/geomagnetic_model.hpp"
#include "mwd/core/qc_flags.hpp"

namespace mwd::common {
namespace {

constexpr std::int64_t kNsPerDay = 86'400'000'000'000LL;
constexpr std::int64_t kDay20250101 = 20089;  // days since 1970-01-01

ReferenceSite site_at(double lat, double lon, double height_m = 0.0) {
  ReferenceSite site;
  site.latitude_deg = lat;
  site.longitude_deg = lon;
  site.height_m = height_m;
  return site;
}

SiteReference make(const TypedReference& typed, const std::optional<ReferenceSite>& site) {
  auto reference = SiteReference::create(typed, site);
  EXPECT_TRUE(reference.ok()) << reference.status().message();
  return reference.ok() ? *reference : SiteReference{};
}

// NOAA's WMM2025 test points (the report's table), as rows of named numbers.
std::vector<std::map<std::string, double>> noaa_points() {
  std::ifstream in(std::string(MWD_REFS_DIR) + "/wmm/wmm2025_report_table.csv");
  EXPECT_TRUE(in) << "reference table missing";
  CsvReader reader(in);
  std::vector<std::map<std::string, double>> points;
  const auto header = reader.next();
  if (!header) return points;
  while (auto record = reader.next()) {
    std::map<std::string, double> point;
    for (std::size_t i = 1; i < header->fields.size(); ++i) {
      point[header->fields[i]] = *parse_csv_number(record->fields.at(i));
    }
    points.push_back(point);
  }
  return points;
}

TEST(SiteReferenceTest, gives_noaa_field_dip_and_declination_at_every_published_point) {
  const auto points = noaa_points();
  ASSERT_EQ(points.size(), 12u);
  for (const auto& p : points) {
    // GIVEN a site at a published test point, nothing typed
    const SiteReference reference =
        make({}, site_at(p.at("lat_deg"), p.at("lon_deg"), p.at("height_km") * 1000.0));
    // WHEN asked for the reference at the point's date
    const DayReference day = reference.at_year(p.at("decimal_year"));
    // THEN total field, dip and declination are NOAA's (0.3 nT, 0.01 deg: the table's rounding)
    EXPECT_EQ(day.source, "wmm2025");
    EXPECT_FALSE(day.unavailable);
    EXPECT_TRUE(day.declination_from_model);
    ASSERT_TRUE(day.field.total_field_nT && day.field.dip_deg);
    EXPECT_NEAR(*day.field.total_field_nT, p.at("F_nT"), 0.3) << p.at("lat_deg");
    EXPECT_NEAR(*day.field.dip_deg, p.at("I_deg"), 0.01) << p.at("lat_deg");
    EXPECT_NEAR(day.field.declination_deg, p.at("D_deg"), 0.01) << p.at("lat_deg");
  }
}

TEST(SiteReferenceTest, a_utc_day_is_evaluated_at_its_start_as_noaa_reckons_the_date) {
  // GIVEN the first published point's site (80 N, 0 E, surface) and 2025-01-01 = 2025.0
  const SiteReference reference = make({}, site_at(80.0, 0.0));
  const DayReference day = reference.for_day(kDay20250101);
  // THEN the day's reference is the point's: F 55178.5 nT, I 83.21, D 1.28 (NOAA)
  EXPECT_NEAR(*day.field.total_field_nT, 55178.5, 0.3);
  EXPECT_NEAR(*day.field.dip_deg, 83.21, 0.01);
  EXPECT_NEAR(day.field.declination_deg, 1.28, 0.01);
  // AND any later day is the evaluator's at that day's decimal year, exactly
  const std::int64_t later = kDay20250101 + 700;
  auto model = builtin_geomagnetic_model("wmm2025");
  ASSERT_TRUE(model.ok());
  auto field = core::evaluate_geomagnetic_field(*model, {80.0, 0.0, 0.0},
                                                core::decimal_year_from_unix_ns(later * kNsPerDay));
  ASSERT_TRUE(field.ok());
  const DayReference then = reference.for_day(later);
  EXPECT_EQ(*then.field.total_field_nT, field->total_nT);
  EXPECT_EQ(then.field.declination_deg, field->declination_deg);
}

TEST(SiteReferenceTest, a_typed_value_overrides_the_models_value_by_value) {
  // GIVEN a typed declination (a local survey's) and grid convergence, field and dip untyped
  TypedReference typed;
  typed.field.declination_deg = 3.5;
  typed.field.grid_convergence_deg = -0.7;
  typed.declination_typed = true;
  const SiteReference reference = make(typed, site_at(80.0, 0.0));
  const DayReference day = reference.for_day(kDay20250101);
  // THEN the declination is the typed one, field and dip the model's, convergence typed
  EXPECT_EQ(day.field.declination_deg, 3.5);
  EXPECT_FALSE(day.declination_from_model);
  EXPECT_NEAR(*day.field.total_field_nT, 55178.5, 0.3);
  EXPECT_NEAR(*day.field.dip_deg, 83.21, 0.01);
  EXPECT_EQ(day.field.grid_convergence_deg, -0.7);
  EXPECT_EQ(day.source, "wmm2025");
  EXPECT_EQ(reference.describe(), "wmm2025@80.0000,0.0000,0m:F,I");
  // AND a typed field and dip, the declination from the model
  TypedReference field_typed;
  field_typed.field.total_field_nT = 50000.0;
  field_typed.field.dip_deg = 60.0;
  const DayReference other = make(field_typed, site_at(80.0, 0.0)).for_day(kDay20250101);
  EXPECT_EQ(*other.field.total_field_nT, 50000.0);
  EXPECT_EQ(*other.field.dip_deg, 60.0);
  EXPECT_NEAR(other.field.declination_deg, 1.28, 0.01);
  // AND without a site every day is the typed values
  const SiteReference plain = make(field_typed, std::nullopt);
  EXPECT_FALSE(plain.has_model());
  EXPECT_EQ(plain.for_day(0).source, "typed");
  EXPECT_EQ(plain.describe(), "typed");
}

TEST(SiteReferenceTest, refuses_a_site_it_cannot_evaluate_naming_the_key) {
  const auto message = [](const TypedReference& typed, const ReferenceSite& site) {
    auto reference = SiteReference::create(typed, site);
    return reference.ok() ? std::string("accepted") : reference.status().message();
  };
  ReferenceSite unknown = site_at(10.0, 20.0);
  unknown.model = "igrf13";
  EXPECT_NE(message({}, unknown).find("wmm2025, wmm2020"), std::string::npos);
  ReferenceSite no_latitude = site_at(10.0, 20.0);
  no_latitude.latitude_deg.reset();
  EXPECT_NE(message({}, no_latitude).find("latitude_deg"), std::string::npos);
  EXPECT_NE(message({}, site_at(95.0, 0.0)).find("latitude_deg"), std::string::npos);
  EXPECT_NE(message({}, site_at(0.0, 400.0)).find("longitude_deg"), std::string::npos);
  EXPECT_NE(message({}, site_at(0.0, 0.0, -20'000.0)).find("height_m"), std::string::npos);
  TypedReference all;
  all.field.total_field_nT = 50000.0;
  all.field.dip_deg = 60.0;
  all.declination_typed = true;
  EXPECT_NE(message(all, site_at(0.0, 0.0)).find("gives nothing"), std::string::npos);
}

TEST(SiteReferenceTest, outside_the_validity_window_the_models_values_are_absent_and_flagged) {
  // GIVEN WMM2025 (2025.0 to 2030.0) and a day in 2024, and one in 2030 after its end
  const SiteReference reference = make({}, site_at(80.0, 0.0));
  for (const std::int64_t day : {kDay20250101 - 200, kDay20250101 + 365 * 5 + 10}) {
    const DayReference dated = reference.for_day(day);
    // THEN nothing from the model: no field, no dip, the source "none"
    EXPECT_TRUE(dated.unavailable);
    EXPECT_EQ(dated.source, "none");
    EXPECT_FALSE(dated.field.total_field_nT);
    EXPECT_FALSE(dated.field.dip_deg);
    // AND a solution with it is flagged and has no true or grid azimuth
    core::AttitudeSolution solution;
    solution.azimuth_magnetic_deg = 10.0;
    solution.azimuth_true_deg = 10.0;
    solution.azimuth_grid_deg = 10.0;
    apply_site_reference(solution, dated);
    EXPECT_NE(solution.qc & core::kQcReferenceUnavailable, 0u);
    EXPECT_FALSE(solution.azimuth_true_deg);
    EXPECT_FALSE(solution.azimuth_grid_deg);
    EXPECT_EQ(*solution.azimuth_magnetic_deg, 10.0);
    // AND the start check names the window
    const core::Status valid = reference.check_valid_at(day * kNsPerDay + 3'600'000'000'000LL);
    ASSERT_FALSE(valid.ok());
    EXPECT_NE(valid.message().find("2025.00 to 2030.00"), std::string::npos) << valid.message();
  }
  EXPECT_TRUE(reference.check_valid_at(kDay20250101 * kNsPerDay).ok());
  // AND a typed declination still gives the true azimuth, flagged for the missing field check
  TypedReference typed;
  typed.field.declination_deg = 2.0;
  typed.declination_typed = true;
  const DayReference dated = make(typed, site_at(80.0, 0.0)).for_day(kDay20250101 - 1);
  core::AttitudeSolution solution;
  solution.azimuth_true_deg = 12.0;
  apply_site_reference(solution, dated);
  EXPECT_NE(solution.qc & core::kQcReferenceUnavailable, 0u);
  EXPECT_EQ(*solution.azimuth_true_deg, 12.0);
  EXPECT_EQ(core::qc_to_string(core::kQcReferenceUnavailable), "reference_unavailable");
}

TEST(SiteReferenceTest, the_daily_cache_evaluates_once_per_utc_day) {
  const SiteReference reference = make({}, site_at(80.0, 0.0));
  DailyReference cache;
  // GIVEN 100 Hz samples for ten minutes of one day
  const std::int64_t start = kDay20250101 * kNsPerDay + 12 * 3'600'000'000'000LL;
  for (std::int64_t i = 0; i < 60'000; ++i) cache.at(reference, start + i * 10'000'000);
  // THEN the model was evaluated once
  EXPECT_EQ(cache.evaluations(), 1u);
  // WHEN the samples cross midnight, and one comes late from the day before
  const std::int64_t midnight = (kDay20250101 + 1) * kNsPerDay;
  const DayReference before = cache.at(reference, midnight - 1);
  const DayReference after = cache.at(reference, midnight);
  EXPECT_EQ(cache.evaluations(), 2u);
  EXPECT_NE(*before.field.total_field_nT, *after.field.total_field_nT);  // secular variation
  EXPECT_EQ(*after.field.total_field_nT, *reference.for_day(kDay20250101 + 1).field.total_field_nT);
  cache.at(reference, midnight - 1);
  EXPECT_EQ(cache.evaluations(), 3u);
  // AND a time before 1970 is on the day before (floor, not truncation)
  EXPECT_EQ(utc_day_of(-1), -1);
  EXPECT_EQ(utc_day_of(0), 0);
  EXPECT_EQ(utc_day_of(kNsPerDay - 1), 0);
}

}  // namespace
}  // namespace mwd::common
