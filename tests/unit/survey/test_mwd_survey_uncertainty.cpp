// mwd-survey uncertainty and msa as real processes: ISCWSA well #1 through the command line
// (the published totals at every station, in metres and in feet), bad rows and flags; MSA on a
// simulated run with axial interference, in both input forms, and its refusal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/common/csv.hpp"
#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/test/csv_table.hpp"
#include "mwd/test/process.hpp"

namespace mwd {
namespace {

using Table = test::CsvTable;
using test::load_csv;
using test::parse_csv;

test::ProcessResult survey(const std::vector<std::string>& args, const std::string& input) {
  std::vector<std::string> argv{MWD_SURVEY_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::run_process(argv, input);
}

// Well #1's path as the tool reads it (md,inc,azi; well, tvd, toolface_deg pass through), md
// divided by `md_divisor` (0.3048 for the same well in feet).
std::string well_one_input(double md_divisor = 1.0) {
  const Table path = load_csv(std::string(MWD_REFS_DIR) + "/iscwsa/wellpath_iscwsa1.csv");
  std::ostringstream csv;
  csv << "well,md,inc,azi,tvd,toolface_deg\n";
  csv.precision(17);
  for (std::size_t r = 0; r < path.rows.size(); ++r) {
    csv << path.cell(r, "well") << "," << path.number(r, "md") / md_divisor << ","
        << path.cell(r, "inc_deg") << "," << path.cell(r, "azi_deg") << "," << path.cell(r, "tvd")
        << "," << path.cell(r, "toolface_deg") << "\n";
  }
  return csv.str();
}

const std::vector<std::string> kWellOneFlags{
    "uncertainty", "--latitude-deg", "60", "--gravity-ms2",     "9.80665", "--btotal-nt",
    "50000",       "--dip-deg",      "72", "--declination-deg", "-4",      "--model",
    "MWD Rev5.10", "--sigma",        "2"};

std::vector<std::string> with_units(const std::string& units) {
  std::vector<std::string> flags = kWellOneFlags;
  flags.push_back("--units");
  flags.push_back(units);
  return flags;
}

const char* const kElements[6] = {"nn", "ee", "vv", "ne", "nv", "ev"};

TEST(MwdSurveyUncertainty, WellOneMatchesThePublishedTotalsAtEveryStation) {
  // GIVEN ISCWSA well #1 on stdin
  // WHEN mwd-survey computes its uncertainty with the installed Rev 5.10 model
  const auto result = survey(with_units("m"), well_one_input());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  const std::vector<std::string> expected_header{
      "well",         "md",    "inc",          "azi",          "tvd",
      "toolface_deg", "nn",    "ee",           "vv",           "ne",
      "nv",           "ev",    "semi_major_m", "semi_minor_m", "major_azi_deg",
      "vertical_m",   "status"};
  EXPECT_EQ(out.header, expected_header);
  // THEN every station's covariance is the published total, within 1 % or 1e-3 m^2
  const Table published = load_csv(std::string(MWD_REFS_DIR) + "/iscwsa/totals_iscwsa1.csv");
  std::size_t compared = 0;
  for (std::size_t p = 0; p < published.rows.size(); ++p) {
    if (published.cell(p, "model_rev") != "MWD Rev5.10") continue;
    const std::size_t r = compared++;
    ASSERT_LT(r, out.rows.size());
    EXPECT_EQ(out.cell(r, "status"), "ok");
    EXPECT_EQ(out.cell(r, "well"), "ISCWSA1");
    ASSERT_DOUBLE_EQ(out.number(r, "md"), published.number(p, "md"));
    for (const char* e : kElements) {
      std::string upper = e;
      std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
      const double expected = published.number(p, upper);
      EXPECT_NEAR(out.number(r, e), expected, std::max(1e-3, 0.01 * std::abs(expected)))
          << "md " << out.cell(r, "md") << " " << e;
    }
    // AND the 2-sigma ellipse has the covariance's trace and determinant
    const double nn = out.number(r, "nn"), ee = out.number(r, "ee"), ne = out.number(r, "ne");
    const double a = out.number(r, "semi_major_m") / 2.0, b = out.number(r, "semi_minor_m") / 2.0;
    EXPECT_NEAR(a * a + b * b, nn + ee, 1e-4 + 1e-6 * (nn + ee));
    EXPECT_NEAR(a * b, std::sqrt(std::max(0.0, nn * ee - ne * ne)), 1e-3 + 1e-5 * a * b);
    EXPECT_GE(a, b);
    EXPECT_NEAR(out.number(r, "vertical_m"), 2.0 * std::sqrt(out.number(r, "vv")), 1e-5);
  }
  EXPECT_EQ(compared, out.rows.size());
  EXPECT_EQ(compared, 268u);
}

TEST(MwdSurveyUncertainty, TheSameWellInFeetGivesTheSameCovarianceInSquareMetres) {
  // GIVEN well #1 with its depths in feet
  const auto metres = survey(with_units("m"), well_one_input());
  const auto feet = survey(with_units("ft"), well_one_input(0.3048));
  ASSERT_EQ(metres.exit_code, 0) << metres.err;
  ASSERT_EQ(feet.exit_code, 0) << feet.err;
  const Table m = parse_csv(metres.out), f = parse_csv(feet.out);
  ASSERT_EQ(m.rows.size(), f.rows.size());
  // THEN the covariance (m^2) and the ellipse (m) are the same at every station
  for (std::size_t r = 0; r < m.rows.size(); ++r) {
    for (const char* c : {"nn", "ee", "vv", "ne", "nv", "ev", "semi_major_m", "vertical_m"}) {
      EXPECT_NEAR(f.number(r, c), m.number(r, c), 2e-6 + 1e-9 * std::abs(m.number(r, c)))
          << r << " " << c;
    }
  }
}

TEST(MwdSurveyUncertainty, FlagsABadRowAndKeepsTheRest) {
  // GIVEN a survey with a row whose inclination is not a number
  const std::string input = "md,inc,azi,note\n0,0,0,tie\n100,5,40,a\n200,abc,40,b\n300,15,42,c\n";
  const auto result = survey(with_units("m"), input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  // THEN the row is kept, flagged with why, its cells empty; the others are computed
  ASSERT_EQ(out.rows.size(), 4u);
  EXPECT_EQ(out.cell(2, "note"), "b");
  EXPECT_EQ(out.cell(2, "status").rfind("skipped: ", 0), 0u) << out.cell(2, "status");
  EXPECT_EQ(out.cell(2, "nn"), "");
  EXPECT_EQ(out.cell(3, "status"), "ok");
  EXPECT_GT(out.number(3, "ee"), out.number(1, "ee"));
  EXPECT_NE(result.err.find("line 4"), std::string::npos) << result.err;
}

TEST(MwdSurveyUncertainty, RefusesUnknownModelsAndFiles) {
  std::vector<std::string> flags = with_units("m");
  std::replace(flags.begin(), flags.end(), std::string("MWD Rev5.10"), std::string("MWD Rev9"));
  const auto unknown = survey(flags, "md,inc,azi\n0,0,0\n");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("\"MWD Rev5.04\""), std::string::npos) << unknown.err;
  std::vector<std::string> missing_file = with_units("m");
  missing_file.push_back("--model-file");
  missing_file.push_back("/nonexistent/terms.csv");
  const auto no_file = survey(missing_file, "md,inc,azi\n0,0,0\n");
  EXPECT_EQ(no_file.exit_code, 2);
  EXPECT_NE(no_file.err.find("/nonexistent/terms.csv"), std::string::npos) << no_file.err;
  std::vector<std::string> bad_sigma = with_units("m");
  bad_sigma[std::find(bad_sigma.begin(), bad_sigma.end(), "--sigma") - bad_sigma.begin() + 1] = "0";
  EXPECT_EQ(survey(bad_sigma, "md,inc,azi\n0,0,0\n").exit_code, 2);
}

// A run of stations read with axial interference, as CSV in the vector form and the attitude
// form (the attitude and measured field the solver gives).
struct SimulatedRun {
  std::string vectors_csv;
  std::string attitudes_csv;
  std::vector<double> true_azimuth_deg;
};

SimulatedRun simulated_run(bool one_direction) {
  core::SensorErrorModel errors;
  errors.mag_noise_nT = 30.0;
  errors.inclinometer_noise_deg = 0.02;
  errors.hard_iron_nT = Eigen::Vector3d(0.0, 0.0, 700.0);
  errors.soft_iron = Eigen::Vector3d(1.0, 1.0, 1.005).asDiagonal();
  core::SensorSimulator simulator({50000.0, 60.0, 1.0}, errors);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> inc(15.0, 85.0), angle(0.0, 360.0);
  SimulatedRun run;
  std::ostringstream v, a;
  v.precision(12);
  a.precision(12);
  v << "md,gx,gy,gz,hx,hy,hz\n";
  a << "md,inc,azi,toolface,total_field_nt,dip\n";
  for (int i = 0; i < 30; ++i) {
    const core::TrueAttitude truth = one_direction
                                         ? core::TrueAttitude{40.0, 200.0, 12.0 * i}
                                         : core::TrueAttitude{inc(rng), angle(rng), angle(rng)};
    const auto sample = simulator.sample(truth);
    run.true_azimuth_deg.push_back(truth.azimuth_magnetic_deg);
    const Eigen::Vector3d& g = sample.gravity_g;
    const Eigen::Vector3d& h = sample.field_nT;
    v << 100 * i << "," << g.x() << "," << g.y() << "," << g.z() << "," << h.x() << "," << h.y()
      << "," << h.z() << "\n";
    core::SensorReading reading;
    reading.gravity_g = g;
    reading.field_nT = h;
    const auto s = core::solve_attitude(reading, core::SolverConfig{});
    a << 100 * i << "," << *s.inclination_deg << "," << *s.azimuth_magnetic_deg << ","
      << *s.gravity_toolface_deg << "," << *s.total_field_nT << "," << *s.dip_deg << "\n";
  }
  run.vectors_csv = v.str();
  run.attitudes_csv = a.str();
  return run;
}

const std::vector<std::string> kMsaFlags{"msa", "--btotal-nt", "50000", "--dip-deg", "60"};

TEST(MwdSurveyMsa, CorrectsAxialInterferenceBesideTheRawAzimuths) {
  // GIVEN 30 stations over many attitudes with a 700 nT axial bias and 0.5 % axial scale
  const SimulatedRun run = simulated_run(false);
  // WHEN mwd-survey msa runs on the vectors and on the attitudes
  const auto vectors = survey(kMsaFlags, run.vectors_csv);
  const auto attitudes = survey(kMsaFlags, run.attitudes_csv);
  ASSERT_EQ(vectors.exit_code, 0) << vectors.err;
  ASSERT_EQ(attitudes.exit_code, 0) << attitudes.err;
  EXPECT_NE(vectors.err.find("axial_bias_nT"), std::string::npos) << vectors.err;
  const Table v = parse_csv(vectors.out), a = parse_csv(attitudes.out);
  ASSERT_EQ(v.rows.size(), 30u);
  ASSERT_EQ(a.rows.size(), 30u);
  // THEN the corrected azimuths are near the truth, the raw ones kept beside them, far worse;
  // and both input forms give the same corrected azimuth
  double raw_max = 0.0, corrected_max = 0.0;
  for (std::size_t r = 0; r < v.rows.size(); ++r) {
    EXPECT_EQ(v.cell(r, "status"), "ok");
    EXPECT_EQ(v.cell(r, "md"), std::to_string(100 * r));
    raw_max = std::max(raw_max, std::abs(std::remainder(
                                    v.number(r, "azi_raw_deg") - run.true_azimuth_deg[r], 360.0)));
    corrected_max = std::max(
        corrected_max,
        std::abs(std::remainder(v.number(r, "azi_msa_deg") - run.true_azimuth_deg[r], 360.0)));
    EXPECT_NEAR(std::remainder(a.number(r, "azi_msa_deg") - v.number(r, "azi_msa_deg"), 360.0), 0.0,
                1e-4);
    EXPECT_NEAR(std::remainder(a.number(r, "azi_raw_deg") - a.number(r, "azi"), 360.0), 0.0, 1e-5);
    EXPECT_NEAR(v.number(r, "total_field_msa_nt"), 50000.0, 150.0);
  }
  EXPECT_GT(raw_max, 1.0);
  EXPECT_LT(corrected_max, 0.3);
}

TEST(MwdSurveyMsa, RefusesStationsThatCannotSeparateBiasAndScale) {
  // GIVEN stations that differ only in toolface
  const SimulatedRun run = simulated_run(true);
  // WHEN bias and scale are asked for
  const auto result = survey(kMsaFlags, run.vectors_csv);
  // THEN msa refuses with exit 1 (the documented failure status) and says why; with --bias-only it
  // goes ahead
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("do not separate"), std::string::npos) << result.err;
  EXPECT_EQ(result.out, "");
  std::vector<std::string> bias_only = kMsaFlags;
  bias_only.push_back("--bias-only");
  EXPECT_EQ(survey(bias_only, run.vectors_csv).exit_code, 0);
}

}  // namespace
}  // namespace mwd
