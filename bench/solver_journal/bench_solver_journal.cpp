// The solution journal's cost on the solver's path: SolverService::on_raw_sample (solve, select
// toolface, detect stillness, write live and to the kept history) over the in-process bus, without
// a journal (the baseline) and with one, in the same run; then the append alone. The ratio is
// printed at the end. The in-process bus costs far less than Fast DDS, so the share measured here
// is an upper bound of the journal's share in the real solver.
//
//   build/bin/bench_solver_journal [--journal-dir DIR]   (default: the temporary directory)
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "mwd/acquisition/simulator_source.hpp"
#include "mwd/bench/rate_reporter.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/solver/solution_journal.hpp"
#include "mwd/solver/solver_service.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace {

std::filesystem::path journal_dir = std::filesystem::temp_directory_path();

// Three tools' samples over a spread of attitudes, as the acquisition sends them.
const std::vector<mwd::transport::RawSampleMsg>& samples() {
  static const std::vector<mwd::transport::RawSampleMsg> kSamples = [] {
    mwd::core::SensorSimulator sim({}, {});
    std::vector<mwd::transport::RawSampleMsg> out;
    for (std::uint64_t i = 0; i < 3 * 1024; ++i) {
      const auto s = sim.sample({5.0 + static_cast<double>(i % 80), static_cast<double>(i % 360),
                                 static_cast<double>((i * 7) % 360)});
      mwd::transport::RawSampleMsg msg =
          mwd::acquisition::to_raw_sample(s, {}, mwd::messages::kUndefined);
      msg.tool_id = "tool-" + std::to_string(i % 3 + 1);
      msg.sequence = i / 3;
      msg.t_sample_ns = mwd::runtime::wall_clock_ns();
      out.push_back(msg);
    }
    return out;
  }();
  return kSamples;
}

void solve_sample(benchmark::State& state, bool with_journal) {
  mwd::transport::InProcessBus bus;
  mwd::solver::SolverServiceConfig config;
  config.solver.reference.total_field_nT = 50000.0;
  config.solver.reference.dip_deg = 60.0;
  const std::filesystem::path file =
      journal_dir / ("bench-" + std::to_string(::getpid()) + ".journal");
  std::filesystem::remove(file);
  if (with_journal) config.journal_path = file.string();
  auto service = std::make_unique<mwd::solver::SolverService>(
      bus, config,
      std::make_shared<spdlog::logger>("bench", std::make_shared<spdlog::sinks::null_sink_mt>()));
  if (const auto status = service->start(); !status.ok()) {
    state.SkipWithError(status.message().c_str());
    return;
  }
  const auto& input = samples();
  std::size_t i = 0;
  std::uint64_t sequence = 0;
  for (auto _ : state) {
    mwd::transport::RawSampleMsg sample = input[i];
    sample.sequence = sequence++;
    service->on_raw_sample(sample);
    i = (i + 1) % input.size();
  }
  state.SetItemsProcessed(state.iterations());
  service.reset();
  std::filesystem::remove(file);
}

void append_only(benchmark::State& state) {
  const std::filesystem::path file =
      journal_dir / ("bench-append-" + std::to_string(::getpid()) + ".journal");
  std::filesystem::remove(file);
  mwd::solver::SolutionJournal::Recovery recovery;
  auto journal = mwd::solver::SolutionJournal::open(file.string(), 65536, std::chrono::minutes(10),
                                                    mwd::runtime::wall_clock_ns(), recovery);
  if (!journal.ok()) {
    state.SkipWithError(journal.status().message().c_str());
    return;
  }
  mwd::messages::AttitudeMsg a;
  a.tool_id = "tool-1";
  a.model = "exact";
  std::uint64_t sequence = 0;
  for (auto _ : state) {
    a.sequence = sequence++;
    benchmark::DoNotOptimize((*journal)->append(a, static_cast<std::int64_t>(sequence)));
  }
  state.SetItemsProcessed(state.iterations());
  std::filesystem::remove(file);
}

BENCHMARK_CAPTURE(solve_sample, baseline_no_journal, false);
BENCHMARK_CAPTURE(solve_sample, with_journal, true);
BENCHMARK(append_only);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--journal-dir") == 0 && i + 1 < argc) {
      journal_dir = argv[++i];
    } else {
      std::fprintf(stderr, "unknown argument '%s' (--journal-dir DIR, or Google Benchmark's)\n",
                   argv[i]);
      return 1;
    }
  }
  mwd::bench::RateReporter reporter([](const mwd::bench::Rates& rates) {
    mwd::bench::print_time_ratios(rates, "solve_sample/baseline_no_journal", "samples/s");
  });
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
