// Multi-station analysis on simulated drill-string interference: the sensor simulator's
// magnetometer with an axial bias (hard iron along z) and an axial scale (soft iron on z), plus
// sensor noise, over many attitudes; and the refusals when the attitudes cannot separate terms.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/multi_station.hpp"
#include "mwd/core/sensor_simulator.hpp"

namespace mwd::core {
namespace {

constexpr double kFieldNoiseNt = 30.0;
constexpr double kInclinometerNoiseDeg = 0.02;

struct SurveyRun {
  std::vector<TrueAttitude> truth;
  std::vector<MsaStation> stations;
};

// Stations at the attitudes, read by a simulated tool with the given axial interference.
SurveyRun survey(const std::vector<TrueAttitude>& attitudes, const EarthField& earth,
                 double axial_bias_nT, double axial_scale, std::uint64_t seed) {
  SensorErrorModel errors;
  errors.mag_noise_nT = kFieldNoiseNt;
  errors.inclinometer_noise_deg = kInclinometerNoiseDeg;
  errors.hard_iron_nT = Eigen::Vector3d(0.0, 0.0, axial_bias_nT);
  errors.soft_iron = Eigen::Vector3d(1.0, 1.0, 1.0 + axial_scale).asDiagonal();
  errors.seed = seed;
  SensorSimulator simulator(earth, errors);
  SurveyRun run;
  run.truth = attitudes;
  for (const auto& attitude : attitudes) {
    const SimulatedSample sample = simulator.sample(attitude);
    run.stations.push_back({sample.gravity_g, sample.field_nT});
  }
  return run;
}

double azimuth_deg(const MsaStation& station) {
  SensorReading reading;
  reading.gravity_g = station.gravity;
  reading.field_nT = station.field_nT;
  return *solve_attitude(reading, SolverConfig{}).azimuth_magnetic_deg;
}

double wrapped(double deg) {
  return std::remainder(deg, 360.0);
}

// Many attitudes of a run: inclination 15..85 deg, azimuth and toolface all round.
std::vector<TrueAttitude> spread_attitudes(int count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> inc(15.0, 85.0), angle(0.0, 360.0);
  std::vector<TrueAttitude> attitudes;
  for (int i = 0; i < count; ++i) attitudes.push_back({inc(rng), angle(rng), angle(rng)});
  return attitudes;
}

struct AzimuthErrors {
  double rms = 0.0;
  double max = 0.0;
};

AzimuthErrors azimuth_errors(const SurveyRun& run, const MsaCorrection* correction) {
  AzimuthErrors e;
  for (std::size_t i = 0; i < run.stations.size(); ++i) {
    MsaStation station = run.stations[i];
    if (correction) station.field_nT = msa_corrected_field(station.field_nT, *correction);
    const double d = std::abs(wrapped(azimuth_deg(station) - run.truth[i].azimuth_magnetic_deg));
    e.rms += d * d;
    e.max = std::max(e.max, d);
  }
  e.rms = std::sqrt(e.rms / static_cast<double>(run.stations.size()));
  return e;
}

class MsaOnAxialInterference : public ::testing::TestWithParam<double> {};

TEST_P(MsaOnAxialInterference, CorrectedAzimuthIsBackWithinTheSensorNoise) {
  // GIVEN 40 stations over many attitudes, read with an axial bias and a 0.5 % axial scale
  const double bias_nT = GetParam();
  const EarthField earth{50000.0, 60.0, 1.0};
  const auto attitudes = spread_attitudes(40);
  const SurveyRun interfered = survey(attitudes, earth, bias_nT, 0.005, 11);
  const SurveyRun clean =
      survey(attitudes, earth, 0.0, 0.0, 11);  // the same noise, no interference
  // WHEN MSA estimates the axial bias and scale against the reference field
  auto result = multi_station_analysis(interfered.stations, {50000.0, 60.0});
  ASSERT_TRUE(result.ok()) << result.status().message();
  // THEN it finds them within 3 sigma of the truth
  EXPECT_NEAR(result->correction.axial_bias_nT, bias_nT, 3.0 * result->sigma.axial_bias_nT);
  EXPECT_NEAR(result->correction.axial_scale, 0.005, 3.0 * result->sigma.axial_scale);
  EXPECT_LT(result->sigma.axial_bias_nT, 30.0);
  // AND the corrected azimuths are as good as the noise alone allows, the raw ones far worse
  const AzimuthErrors raw = azimuth_errors(interfered, nullptr);
  const AzimuthErrors noise = azimuth_errors(clean, nullptr);
  const AzimuthErrors corrected = azimuth_errors(interfered, &result->correction);
  EXPECT_GT(raw.max, 3.0 * noise.max);
  EXPECT_LE(corrected.rms, 1.2 * noise.rms);
  EXPECT_LE(corrected.max, 1.2 * noise.max);
  std::cout << "[ figures  ] MSA, axial bias " << bias_nT << " nT, scale 0.5 %: estimated "
            << result->correction.axial_bias_nT << " +- " << result->sigma.axial_bias_nT
            << " nT, scale " << result->correction.axial_scale << " +- "
            << result->sigma.axial_scale << " (correlation " << result->max_correlation
            << "); azimuth error rms/max raw " << raw.rms << "/" << raw.max << " deg, corrected "
            << corrected.rms << "/" << corrected.max << " deg, noise alone " << noise.rms << "/"
            << noise.max << " deg\n";
}

INSTANTIATE_TEST_SUITE_P(AxialBiases, MsaOnAxialInterference,
                         ::testing::Values(200.0, 500.0, 1000.0));

TEST(Msa, TransverseBiasesToo) {
  // GIVEN interference with transverse biases as well, and the option to estimate them
  const EarthField earth{48000.0, 58.0, 1.0};
  SensorErrorModel errors;
  errors.mag_noise_nT = kFieldNoiseNt;
  errors.hard_iron_nT = Eigen::Vector3d(150.0, -250.0, 600.0);
  errors.soft_iron = Eigen::Vector3d(1.0, 1.0, 1.005).asDiagonal();
  SensorSimulator simulator(earth, errors);
  std::vector<MsaStation> stations;
  for (const auto& attitude : spread_attitudes(40)) {
    const auto sample = simulator.sample(attitude);
    stations.push_back({sample.gravity_g, sample.field_nT});
  }
  MsaOptions options;
  options.estimate_transverse_bias = true;
  auto result = multi_station_analysis(stations, {48000.0, 58.0}, options);
  ASSERT_TRUE(result.ok()) << result.status().message();
  // THEN all four come back within 3 sigma
  EXPECT_NEAR(result->correction.x_bias_nT, 150.0, 3.0 * result->sigma.x_bias_nT);
  EXPECT_NEAR(result->correction.y_bias_nT, -250.0, 3.0 * result->sigma.y_bias_nT);
  EXPECT_NEAR(result->correction.axial_bias_nT, 600.0, 3.0 * result->sigma.axial_bias_nT);
  EXPECT_NEAR(result->correction.axial_scale, 0.005, 3.0 * result->sigma.axial_scale);
  EXPECT_EQ(result->parameters.size(), 4u);
}

TEST(Msa, RefusesStationsOfOneHoleDirection) {
  // GIVEN stations that differ only in toolface (one inclination and azimuth): the axial field
  // is the same at each, so an axial bias and an axial scale cannot be told apart
  std::vector<TrueAttitude> attitudes;
  for (int i = 0; i < 12; ++i) attitudes.push_back({45.0, 120.0, 30.0 * i});
  const SurveyRun run = survey(attitudes, {50000.0, 60.0, 1.0}, 500.0, 0.005, 3);
  // WHEN both are asked for
  auto result = multi_station_analysis(run.stations, {50000.0, 60.0});
  // THEN MSA refuses, naming the pair
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kInsufficientData);
  EXPECT_NE(result.status().message().find("axial_bias_nT and axial_scale"), std::string::npos)
      << result.status().message();
  // AND the bias alone is accepted from the same stations
  MsaOptions bias_only;
  bias_only.estimate_axial_scale = false;
  EXPECT_TRUE(multi_station_analysis(run.stations, {50000.0, 60.0}, bias_only).ok());
}

TEST(Msa, RefusesTransverseBiasesWhenTheToolNeverTurns) {
  // GIVEN stations all at one attitude: hole direction and toolface never change
  std::vector<TrueAttitude> attitudes(12, TrueAttitude{45.0, 120.0, 0.0});
  const SurveyRun run = survey(attitudes, {50000.0, 60.0, 1.0}, 500.0, 0.0, 5);
  MsaOptions options;
  options.estimate_axial_scale = false;
  options.estimate_transverse_bias = true;
  // THEN the axial and transverse biases are refused
  auto result = multi_station_analysis(run.stations, {50000.0, 60.0}, options);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kInsufficientData);
  EXPECT_NE(result.status().message().find("do not separate"), std::string::npos)
      << result.status().message();
}

TEST(Msa, RefusesTooFewStationsAndBadInput) {
  const SurveyRun run = survey(spread_attitudes(3), {50000.0, 60.0, 1.0}, 500.0, 0.005, 5);
  EXPECT_EQ(multi_station_analysis(run.stations, {50000.0, 60.0}).status().code(),
            StatusCode::kInsufficientData);
  std::vector<MsaStation> bad = run.stations;
  bad.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3)});
  EXPECT_EQ(multi_station_analysis(bad, {50000.0, 60.0}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(multi_station_analysis(run.stations, {50000.0, 95.0}).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mwd::core
