#pragma once
// Google Benchmark's console table, then a table of ratios the benchmark prints from the rates
// collected (items per second of each run, by benchmark name): a benchmark beside its baseline
// in the same run is reported as a ratio.
#include <benchmark/benchmark.h>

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

}  // namespace mwd::bench
