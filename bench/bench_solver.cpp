// Solver throughput for each model beside a baseline loop that calls only the trig and root
// functions the exact model calls, on the same readings; the ratio is printed at the end.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mwd/bench/rate_reporter.hpp"
#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/sensor_simulator.hpp"

namespace {

using mwd::core::AttitudeModel;

// A spread of attitudes from a quantised, noisy tool: what the solver really sees.
const std::vector<mwd::core::SensorReading>& readings() {
  static const std::vector<mwd::core::SensorReading> kReadings = [] {
    mwd::core::SensorErrorModel errors;
    errors.quantize_inclinometer = true;
    errors.quantize_magnetometer = true;
    errors.mag_noise_nT = 100.0;
    mwd::core::SensorSimulator sim({}, errors);
    std::vector<mwd::core::SensorReading> out;
    for (int i = 0; i < 4096; ++i) {
      const double inc = 0.5 + std::fmod(i * 7.31, 89.0);
      out.push_back(
          sim.sample({inc, std::fmod(i * 13.7, 360.0), std::fmod(i * 29.3, 360.0)}).reading());
    }
    return out;
  }();
  return kReadings;
}

void solve_model(benchmark::State& state, AttitudeModel model) {
  mwd::core::SolverConfig config;
  config.model = model;
  config.reference.total_field_nT = 50000.0;
  config.reference.dip_deg = 60.0;
  const auto& input = readings();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mwd::core::solve_attitude(input[i], config));
    i = (i + 1) & (input.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// The transcendental work of one exact solution: two sines and a root for Gz, hypot for
// |Gxy|, atan2 for inclination, toolface, azimuth and magnetic toolface, asin for dip, and
// the norms of G, B and the east vector.
void trig_baseline(benchmark::State& state) {
  const auto& input = readings();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& r = input[i];
    const double ax = r.inclinometer->alpha_x_deg * 0.017453292519943295;
    const double ay = r.inclinometer->alpha_y_deg * 0.017453292519943295;
    const double sx = std::sin(ax), sy = std::sin(ay);
    const double gz = std::sqrt(1.0 - sx * sx - sy * sy);
    const double bx = r.field_nT.x(), by = r.field_nT.y(), bz = r.field_nT.z();
    const double gxy = std::hypot(sx, sy);
    double sum = std::atan2(gxy, gz) + std::atan2(sx, sy) + std::atan2(bx * sy, by * gz) +
                 std::atan2(bz * sx, bx * gz);
    sum += std::asin((sx * bx + sy * by + gz * bz) * 1e-5 / 2.0);
    sum += std::sqrt(bx * bx + by * by + bz * bz) + std::sqrt(sx * sx + sy * sy + gz * gz) +
           std::sqrt(bx * bx + by * by);
    benchmark::DoNotOptimize(sum);
    i = (i + 1) & (input.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(trig_baseline);
BENCHMARK_CAPTURE(solve_model, exact, AttitudeModel::kExact);
BENCHMARK_CAPTURE(solve_model, paper, AttitudeModel::kPaper);
BENCHMARK_CAPTURE(solve_model, paper_corrected, AttitudeModel::kPaperCorrected);
BENCHMARK_CAPTURE(solve_model, eq3, AttitudeModel::kEq3);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  mwd::bench::RateReporter reporter([](const mwd::bench::Rates& rates) {
    mwd::bench::print_time_ratios(rates, "trig_baseline", "solutions/s");
  });
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
