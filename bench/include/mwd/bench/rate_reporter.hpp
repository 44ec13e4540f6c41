#pragma once
// Google Benchmark's console table, then a table of ratios the benchmark prints from the rates
// collected (items per second of each run, by benchmark name): a benchmark beside its baseline
// in the same run is reported as a ratio.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mwd::bench {

using Rates = std::map<std::string, double>;

class RateReporter : public benchmark::ConsoleReporter {
 public:
  explicit RateReporter(std::function<void(const Rates&)> print_ratios)
      : print_ratios_(std::move(print_ratios)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration) continue;
      const auto it = run.counters.find("items_per_second");
      if (it != run.counters.end()) rates_[run.benchmark_name()] = it->second.value;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    print_ratios_(rates_);
  }

 private:
  std::function<void(const Rates&)> print_ratios_;
  Rates rates_;
};

// The table most benchmarks print: each one's rate (`unit`, e.g. "samples/s") and its time
// against the baseline's (the baseline's rate over its own; 0 when either is missing).
inline void print_time_ratios(const Rates& rates, const std::string& baseline, const char* unit) {
  const auto base = rates.find(baseline);
  const double baseline_rate = base != rates.end() ? base->second : 0.0;
  std::printf("\n%-36s %14s %24s\n", "benchmark", unit, "time / baseline's time");
  for (const auto& [name, rate] : rates) {
    std::printf("%-36s %14.0f %24.3f\n", name.c_str(), rate, rate > 0 ? baseline_rate / rate : 0.0);
  }
}

}  // namespace mwd::bench
