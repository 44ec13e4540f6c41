// MCAP throughput: Reader::read_messages over 1 M messages of 100 bytes for each compression,
// beside a baseline in the same run (fread of the same file into a buffer, summing its bytes),
// and Writer throughput. The ratio to the baseline is printed at the end.
//
// The files are written once, to $TMPDIR (or /tmp), and removed at exit; the first read warms
// the page cache, so the reads measure the library, not the disk.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mwd/bench/rate_reporter.hpp"
#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/mcap/mcap_writer.hpp"

namespace {

using mwd::mcap::Compression;

constexpr std::uint32_t kMessages = 1000000;
constexpr std::size_t kPayload = 100;

std::string temp_dir() {
  const char* t = std::getenv("TMPDIR");
  return std::string(t != nullptr ? t : "/tmp") + "/bench_mcap_" + std::to_string(::getpid());
}

// A raw-sample-like payload: counters and slowly varying values in the first bytes, noise after.
void fill_payload(std::uint32_t i, std::uint8_t* p) {
  std::uint32_t x = i * 2654435761U + 12345U;
  for (std::size_t k = 0; k < kPayload; ++k) {
    x = x * 1103515245U + 12345U;
    p[k] =
        k < 8 ? static_cast<std::uint8_t>(i >> (8 * (k % 4))) : static_cast<std::uint8_t>(x >> 24);
  }
}

bool write_file(const std::string& path, Compression c, std::uint32_t count) {
  mwd::mcap::WriterOptions o;
  o.compression = c;
  auto w = mwd::mcap::Writer::open(path, o);
  if (!w.ok()) return false;
  const auto schema = w.value().add_schema("mwd::idl::RawSample", "omgidl", "struct RawSample {};");
  const auto channel = w.value().add_channel(*schema, "mwd/raw_sample", "cdr", {});
  std::uint8_t data[kPayload];
  for (std::uint32_t i = 0; i < count; ++i) {
    fill_payload(i, data);
    if (!w.value().write({*channel, i, 1000ULL * i, 1000ULL * i, data, kPayload}).ok())
      return false;
  }
  return w.value().close().ok();
}

const char* label(Compression c) {
  const char* n = mwd::mcap::compression_name(c);
  return n[0] == '\0' ? "none" : n;
}

struct Files {
  std::string dir = temp_dir();
  std::map<Compression, std::string> paths;
  Files() {
    std::filesystem::create_directories(dir);
    for (Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
      const std::string p = dir + "/read_" + label(c) + ".mcap";
      if (!write_file(p, c, kMessages)) std::fprintf(stderr, "cannot write %s\n", p.c_str());
      paths[c] = p;
    }
  }
  ~Files() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

Files& files() {
  static Files made;  // once, on first use
  return made;
}

void raw_read(benchmark::State& state, Compression c) {
  const std::string& path = files().paths[c];
  std::vector<unsigned char> buffer(1 << 20);
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
      state.SkipWithError("cannot open the file");
      return;
    }
    std::uint64_t sum = 0;
    std::size_t n;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) {
      for (std::size_t i = 0; i < n; ++i) sum += buffer[i];
      bytes += n;
    }
    std::fclose(f);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kMessages);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

void read_messages(benchmark::State& state, Compression c) {
  const std::string& path = files().paths[c];
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    auto reader = mwd::mcap::Reader::open(path);
    if (!reader.ok()) {
      state.SkipWithError(reader.status().message().c_str());
      return;
    }
    std::uint64_t sum = 0, count = 0;
    const auto s = reader.value().read_messages(
        {},
        [&](const mwd::mcap::MessageView& m, const mwd::mcap::Channel&, const mwd::mcap::Schema*) {
          sum += m.data[m.size - 1];
          ++count;
          return true;
        });
    if (!s.ok() || count != kMessages) {
      state.SkipWithError("read failed or short");
      return;
    }
    bytes += reader->info().file_size;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kMessages);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}

void write_messages(benchmark::State& state, Compression c) {
  const std::string path = files().dir + "/write_" + label(c) + ".mcap";
  constexpr std::uint32_t kWrite = 200000;
  for (auto _ : state) {
    if (!write_file(path, c, kWrite)) {
      state.SkipWithError("write failed");
      return;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kWrite);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * kWrite * kPayload);
}

BENCHMARK_CAPTURE(raw_read, none_file, Compression::kNone)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(read_messages, none, Compression::kNone)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(raw_read, zstd_file, Compression::kZstd)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(read_messages, zstd, Compression::kZstd)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(raw_read, lz4_file, Compression::kLz4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(read_messages, lz4, Compression::kLz4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(write_messages, none, Compression::kNone)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(write_messages, zstd, Compression::kZstd)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(write_messages, lz4, Compression::kLz4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Each read's rate and its time ratio to the raw read of the same file (how many times longer
// than just reading the bytes), after the usual table. Rates are per wall-clock second.
void print_ratios(const mwd::bench::Rates& rates) {
  std::printf("\n%-28s %16s %26s\n", "benchmark", "messages/s", "time ratio to raw read");
  for (const auto& [name, rate] : rates) {
    std::string raw;
    for (const char* c : {"none", "zstd", "lz4"}) {
      if (name == std::string("read_messages/") + c + "/real_time") {
        raw = std::string("raw_read/") + c + "_file/real_time";
      }
    }
    const auto base = raw.empty() ? rates.end() : rates.find(raw);
    if (base != rates.end() && base->second > 0 && rate > 0) {
      std::printf("%-28s %16.0f %26.2f\n", name.c_str(), rate, base->second / rate);
    } else {
      std::printf("%-28s %16.0f %26s\n", name.c_str(), rate, "-");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  files();  // write the files before any timing
  mwd::bench::RateReporter reporter(print_ratios);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
