// mwd-pipeline-latency: the latency of the rig's real processes, beside a bare Fast DDS relay.
//
// It plays the acquisition side: raw samples of N tools at the sample rate, paced to absolute
// deadlines, each stamped with the wall clock as it is written (one host, so one clock). For
// each N it runs
//   rig:   the real mwd-solver and mwd-gateway as child processes on a private domain, the
//          gateway's serial device the slave of a pty this tool reads. Measured: publish ->
//          attitude at this tool's subscriber (two DDS hops through the solver), every tool and
//          sample; and publish -> legacy frame read from the pty for the gateway's tool (tool 0,
//          whose azimuth names the sample, see tool_simulator.hpp).
//   relay: mwd-bare-relay instead of the solver (and no gateway), publish -> attitude the same
//          way: the floor of two Fast DDS hops with messages of the same size.
// Then it runs the real mwd-acquisition with a scenario of as many tools as the largest run,
// and reads its resident memory beside the solver's and gateway's at the end of that run.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/fmt/fmt.h>

#include "child_process.hpp"
#include "latency_stats.hpp"
#include "mwd/core/legacy_frame.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/serial/serial_config.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "tool_simulator.hpp"

namespace {

using mwd::bench::ChildProcess;
using mwd::bench::FrameTimeline;
using mwd::bench::LatencySummary;
using mwd::bench::ProcessMemory;
using mwd::bench::SampleLedger;
using mwd::core::Status;
using mwd::core::StatusCode;

constexpr const char* kTool = "mwd-pipeline-latency";
constexpr int kExitFailure = mwd::service::kExitFailure;
constexpr int kExitBadConfig = mwd::service::kExitUsage;
// Samples of tool 0 published after both ends first answered, before measuring starts.
constexpr int kWarmupExtraSamples = 20;

enum class PathKind { kRig, kRelay };
const char* path_name(PathKind path) {
  return path == PathKind::kRig ? "rig" : "relay";
}

struct Options {
  std::vector<int> tools{1, 10, 100};
  double seconds = 10.0;
  double rate_hz = 100.0;
  std::string phase = "burst";  // burst: every tool at the tick; spread: tools staggered over it
  std::string bin_dir;          // empty: this executable's directory
  int baud = 921600;
  int drain_ms = 2000;
  double warmup_timeout_s = 30.0;
  double acquisition_seconds = 5.0;  // 0: no acquisition run
  std::string service_log_level = "info";
  std::string json_path;
  std::string csv_dir;   // one CSV of every sample per run, when set
  std::string work_dir;  // empty: a fresh directory under $TMPDIR, removed at the end
  bool keep_work_dir = false;
  std::string log_level = "info";
  mwd::transport::FastDdsBusConfig bus;
  bool domain_given = false;
};

struct RunResult {
  int tools = 0;
  PathKind path = PathKind::kRig;
  int domain_id = 0;
  SampleLedger::Totals totals;
  LatencySummary latency;
  std::uint64_t publish_errors = 0;
  double measured_s = 0.0;
  double throughput_per_s = 0.0;
  double max_publish_late_us = 0.0;
  std::optional<FrameTimeline::Totals> frames;
  LatencySummary frame_latency;
  std::map<std::string, ProcessMemory> memory;
  std::map<std::string, std::string> shutdown_lines;  // each service's last summary line
};

struct AcquisitionResult {
  int tools = 0;
  int domain_id = 0;
  double seconds = 0.0;
  std::uint64_t received = 0;
  double received_per_s = 0.0;
  ProcessMemory memory;
};

// Everything a run needs that does not change between runs.
struct Context {
  Options options;
  std::string bin_dir;
  std::string work_dir;
  std::shared_ptr<spdlog::logger> logger;
  mwd::runtime::ShutdownSignal* shutdown = nullptr;
};

int fail(int code, const std::string& message) {
  std::cerr << kTool << ": error: " << message << "\n";
  return code;
}

std::string own_directory() {
  char path[PATH_MAX];
  const ssize_t length = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) return ".";
  path[length] = '\0';
  return std::filesystem::path(path).parent_path().string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string load_average() {
  std::istringstream fields(read_text("/proc/loadavg"));
  std::string one, five, fifteen;
  fields >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

// The last line of a log that contains `marker`, without the spdlog prefix.
std::string last_line_with(const std::string& log, const std::string& marker) {
  std::istringstream lines(log);
  std::string line, found;
  while (std::getline(lines, line)) {
    if (line.find(marker) != std::string::npos) found = line;
  }
  const auto start = found.find(marker);
  return start == std::string::npos ? found : found.substr(start);
}

void sleep_until_monotonic(std::int64_t deadline_ns) {
  timespec when{};
  when.tv_sec = static_cast<time_t>(deadline_ns / 1000000000);
  when.tv_nsec = static_cast<long>(deadline_ns % 1000000000);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &when, nullptr) == EINTR) {
  }
}

std::int64_t monotonic_ns() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

// The children of one run. Destroying it stops whatever still runs.
class Services {
 public:
  Status start(const Context& ctx, const std::string& name, std::vector<std::string> args) {
    std::vector<std::string> argv{ctx.bin_dir + "/" + name};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--log-level", ctx.options.service_log_level});
    if (!ctx.options.bus.qos_file.empty()) {
      argv.insert(argv.end(), {"--qos-file", ctx.options.bus.qos_file});
    }
    const std::string log = ctx.work_dir + "/" + name + "-" + std::to_string(++started_) + ".log";
    auto child = ChildProcess::start(name, argv, log);
    if (!child.ok()) return child.status();
    children_.push_back(std::move(child).value());
    return {};
  }

  // The first child that is no longer running, with its status and log, as an error.
  Status check_alive() {
    for (auto& child : children_) {
      if (const auto status = child->exit_status()) {
        return {StatusCode::kIoError, child->name() + " exited with status " +
                                          std::to_string(*status) + "; its log (" +
                                          child->log_path() + "):\n" + child->log_tail()};
      }
    }
    return {};
  }

  // A message naming each child and the end of its log, for a service that did not answer.
  std::string logs() const {
    std::string text;
    for (const auto& child : children_) {
      text += "--- " + child->name() + " (" + child->log_path() + "):\n" + child->log_tail(1500);
    }
    return text;
  }

  std::map<std::string, ProcessMemory> memory() const {
    std::map<std::string, ProcessMemory> memory;
    for (const auto& child : children_) {
      auto read = mwd::bench::read_process_memory(child->pid());
      if (read.ok()) memory[child->name()] = *read;
    }
    return memory;
  }

  // SIGTERM to every child, then waits for each. Fails naming a child that had to be killed
  // or exited with a non-zero status.
  Status stop_all(std::map<std::string, std::string>* shutdown_lines) {
    for (auto& child : children_) {
      if (child->running()) ::kill(child->pid(), SIGTERM);
    }
    std::string problems;
    for (auto& child : children_) {
      const int status = child->stop();
      if (child->killed()) {
        problems += child->name() + " did not stop on SIGTERM and was killed; ";
      } else if (status != 0) {
        problems += child->name() + " exited with status " + std::to_string(status) + " (log " +
                    child->log_path() + "); ";
      }
      if (shutdown_lines != nullptr) {
        const std::string log = child->log_tail(20000);
        for (const char* marker : {"at shutdown:", "stopped:", "relayed"}) {
          const std::string line = last_line_with(log, marker);
          if (!line.empty()) (*shutdown_lines)[child->name()] = line;
        }
      }
    }
    children_.clear();
    if (!problems.empty()) return {StatusCode::kIoError, problems};
    return {};
  }

 private:
  std::vector<std::unique_ptr<ChildProcess>> children_;
  int started_ = 0;
};

// Reads the pty master on its own thread, decodes frames and matches them to tool 0's samples.
class FrameReader {
 public:
  FrameReader(int master_fd, FrameTimeline& timeline)
      : fd_(master_fd), timeline_(timeline), thread_([this] { run(); }) {}
  ~FrameReader() {
    stop_.store(true);
    thread_.join();
  }
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

 private:
  void run() {
    mwd::core::LegacyFrameDecoder decoder(mwd::core::kDefaultLegacyHeader);
    std::vector<mwd::core::LegacyFrameValues> frames;
    std::uint8_t buffer[512];
    while (!stop_.load()) {
      pollfd ready{fd_, POLLIN, 0};
      if (::poll(&ready, 1, 50) <= 0) continue;
      if ((ready.revents & POLLIN) == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));  // hang-up: nobody open yet
        continue;
      }
      const ssize_t got = ::read(fd_, buffer, sizeof buffer);
      const std::int64_t t_read = mwd::runtime::wall_clock_ns();
      if (got <= 0) {
        if (got < 0 && errno != EINTR && errno != EAGAIN) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        continue;
      }
      frames.clear();
      decoder.push(buffer, static_cast<std::size_t>(got), frames);
      for (const auto& frame : frames) {
        if (const auto residue = mwd::bench::frame_sequence_residue(frame)) {
          timeline_.frame_read(*residue, t_read);
        } else {
          timeline_.frame_unmatched();
        }
      }
    }
  }

  int fd_;
  FrameTimeline& timeline_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::vector<std::string> bus_args(int domain_id) {
  return {"--domain-id", std::to_string(domain_id)};
}

mwd::transport::FastDdsBusConfig own_bus_config(const Context& ctx, int domain_id) {
  mwd::transport::FastDdsBusConfig config = ctx.options.bus;
  config.domain_id = domain_id;
  config.participant_name = kTool;
  config.logger = ctx.logger;
  return config;
}

// One measured run of `tools` tools over `path`.
mwd::core::Result<RunResult> run_path(const Context& ctx, PathKind path, int tools, int domain_id) {
  const Options& o = ctx.options;
  RunResult result;
  result.tools = tools;
  result.path = path;
  result.domain_id = domain_id;
  const std::string frame_tool = mwd::bench::tool_id_of(0);

  // Declared in the order they must be torn down in reverse.
  std::optional<mwd::serial::test_support::PtyPair> pty;
  FrameTimeline timeline(mwd::bench::kFrameSequenceModulus);
  Services services;
  std::unique_ptr<FrameReader> frame_reader;

  if (path == PathKind::kRig) {
    auto opened = mwd::serial::test_support::PtyPair::open();
    if (!opened.ok()) return opened.status();
    pty.emplace(std::move(opened).value());
    if (auto s = services.start(ctx, "mwd-solver", bus_args(domain_id)); !s.ok()) return s;
    std::vector<std::string> gateway = bus_args(domain_id);
    gateway.insert(
        gateway.end(),
        {"--device", pty->slave_path(), "--baud", std::to_string(o.baud), "--tool-id", frame_tool,
         "--log-store", ctx.work_dir + "/log-store-" + std::to_string(tools) + ".sqlite"});
    if (auto s = services.start(ctx, "mwd-gateway", gateway); !s.ok()) return s;
    frame_reader = std::make_unique<FrameReader>(pty->master_fd(), timeline);
  } else {
    if (auto s = services.start(ctx, "mwd-bare-relay", bus_args(domain_id)); !s.ok()) return s;
  }

  std::atomic<std::uint64_t> warmup_attitudes{0};
  std::unique_ptr<SampleLedger> ledger;
  std::atomic<SampleLedger*> ledger_ptr{nullptr};
  auto made_bus = mwd::transport::make_fastdds_bus(own_bus_config(ctx, domain_id));
  if (!made_bus.ok()) {
    return Status{made_bus.status().code(), "bus: " + made_bus.status().message()};
  }
  std::unique_ptr<mwd::transport::MessageBus> bus = std::move(made_bus).value();
  auto made_writer = bus->writer<mwd::transport::RawSampleMsg>();
  if (!made_writer.ok()) return made_writer.status();
  std::unique_ptr<mwd::transport::Writer<mwd::transport::RawSampleMsg>> writer =
      std::move(made_writer).value();
  auto made_subscription = bus->subscribe<mwd::transport::AttitudeMsg>(
      [&](const mwd::transport::AttitudeMsg& attitude, const mwd::transport::ReceiveInfo&) {
        const std::int64_t t_receive = mwd::runtime::wall_clock_ns();
        if (SampleLedger* l = ledger_ptr.load(std::memory_order_acquire)) {
          l->received(attitude.tool_id, attitude.sequence, attitude.t_sample_ns, t_receive);
        } else if (attitude.tool_id == frame_tool) {
          ++warmup_attitudes;
        }
      });
  if (!made_subscription.ok()) return made_subscription.status();
  std::unique_ptr<mwd::transport::Subscription> subscription = std::move(made_subscription).value();

  std::vector<mwd::bench::ToolSimulator> simulators;
  std::vector<std::string> tool_ids;
  for (int i = 0; i < tools; ++i) {
    simulators.emplace_back(static_cast<std::size_t>(i));
    tool_ids.push_back(simulators.back().tool_id());
  }
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);

  // Warm-up: tool 0 alone until its attitude (and, on the rig, its frame) came back, so
  // discovery and first-sample costs stay out of the figures.
  std::uint64_t sequence = 0;
  {
    const std::int64_t start = monotonic_ns();
    const std::int64_t give_up = start + static_cast<std::int64_t>(o.warmup_timeout_s * 1e9);
    int extra = -1;
    for (std::int64_t deadline = start; extra < kWarmupExtraSamples; deadline += period_ns) {
      if (ctx.shutdown->stop_requested()) return Status{StatusCode::kIoError, "interrupted"};
      if (auto s = services.check_alive(); !s.ok()) return s;
      if (monotonic_ns() > give_up) {
        const bool attitude = warmup_attitudes.load() > 0;
        return Status{
            StatusCode::kIoError,
            fmt::format("{} run, {} tools: no {} within {} s of starting the services; "
                        "their logs:\n{}",
                        path_name(path), tools,
                        attitude ? "legacy frame on the serial line"
                                 : "attitude on " + std::string(mwd::transport::kAttitudeTopic),
                        o.warmup_timeout_s, services.logs())};
      }
      sleep_until_monotonic(deadline);
      mwd::transport::RawSampleMsg msg = simulators[0].sample(sequence);
      msg.t_sample_ns = mwd::runtime::wall_clock_ns();
      timeline.published(sequence, msg.t_sample_ns);
      (void)writer->write(msg);
      ++sequence;
      const bool answered =
          warmup_attitudes.load() > 0 && (path == PathKind::kRelay || timeline.frames_count() > 0);
      if (extra >= 0 || answered) ++extra;
    }
  }

  // The measured window: every tool from this sequence on.
  const std::uint64_t first = sequence;
  const auto ticks = static_cast<std::uint64_t>(std::llround(o.seconds * o.rate_hz));
  ledger = std::make_unique<SampleLedger>(tool_ids, first, ticks);
  timeline.start_window(first);
  ledger_ptr.store(ledger.get(), std::memory_order_release);

  const bool spread = o.phase == "spread";
  std::vector<mwd::transport::RawSampleMsg> batch(static_cast<std::size_t>(tools));
  std::int64_t max_late = 0;
  const std::int64_t start = monotonic_ns() + period_ns;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    if (ctx.shutdown->stop_requested()) return Status{StatusCode::kIoError, "interrupted"};
    if (auto s = services.check_alive(); !s.ok()) return s;
    const std::uint64_t seq = first + k;
    for (int i = 0; i < tools; ++i)
      batch[static_cast<std::size_t>(i)] = simulators[static_cast<std::size_t>(i)].sample(seq);
    const std::int64_t tick = start + static_cast<std::int64_t>(k) * period_ns;
    for (int i = 0; i < tools; ++i) {
      const std::int64_t deadline = spread ? tick + i * period_ns / tools : tick;
      sleep_until_monotonic(deadline);
      max_late = std::max(max_late, monotonic_ns() - deadline);
      auto& msg = batch[static_cast<std::size_t>(i)];
      msg.t_sample_ns = mwd::runtime::wall_clock_ns();
      ledger->published(static_cast<std::size_t>(i), seq, msg.t_sample_ns);
      if (i == 0) timeline.published(seq, msg.t_sample_ns);
      if (!writer->write(msg).ok()) {
        ledger->withdraw(static_cast<std::size_t>(i), seq);
        ++result.publish_errors;
      }
    }
  }

  // Stragglers: a bounded wait for what is still on its way.
  const std::int64_t drain_until = monotonic_ns() + std::int64_t{o.drain_ms} * 1000000;
  while (monotonic_ns() < drain_until) {
    const bool attitudes_done = ledger->received_count() >= ledger->published_count();
    const bool frames_done = path == PathKind::kRelay || timeline.totals().missing == 0;
    if (attitudes_done && frames_done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (auto s = services.check_alive(); !s.ok()) return s;
  result.memory = services.memory();
  if (auto own = mwd::bench::read_process_memory(::getpid()); own.ok()) {
    result.memory[kTool] = *own;
  }

  // Tear down: this tool's endpoints, then the services, then the frame reader and the pty.
  ledger_ptr.store(nullptr);
  subscription.reset();
  writer.reset();
  bus.reset();
  const Status stopped = services.stop_all(&result.shutdown_lines);
  frame_reader.reset();
  if (!stopped.ok()) return stopped;

  if (!o.csv_dir.empty()) {
    const std::string csv =
        o.csv_dir + "/" + path_name(path) + "-" + std::to_string(tools) + ".csv";
    std::ofstream out(csv, std::ios::trunc);
    out << "tool,sequence,publish_ns,latency_ns\n";
    for (const auto& row : ledger->rows()) {
      out << tool_ids[row.tool] << ',' << row.sequence << ',' << row.publish_ns << ','
          << row.latency_ns << '\n';
    }
    if (!out) return Status{StatusCode::kIoError, "cannot write " + csv};
  }
  result.totals = ledger->totals();
  result.latency = mwd::bench::summarize(result.totals.latencies_ns);
  result.measured_s =
      static_cast<double>(result.totals.last_receive_ns - result.totals.first_publish_ns) / 1e9;
  result.throughput_per_s =
      result.measured_s > 0 ? static_cast<double>(result.totals.received) / result.measured_s : 0;
  result.max_publish_late_us = static_cast<double>(max_late) / 1000.0;
  if (path == PathKind::kRig) {
    result.frames = timeline.totals();
    result.frame_latency = mwd::bench::summarize(result.frames->latencies_ns);
  }
  return result;
}

std::string scenario_yaml(int tools, double rate_hz) {
  std::string text = fmt::format(
      "# {} simulated tools for the resident-memory run of mwd-pipeline-latency.\n"
      "rate_hz: {}\nseed: 7\ntemperature_c: 75.0\n"
      "earth: {{total_field_nT: 48500, dip_deg: 65, declination_deg: 3.5}}\n"
      "errors:\n"
      "  inclinometer: {{quantize: true, lsb_deg: 0.025, noise_deg: 0.01}}\n"
      "  magnetometer: {{gain: 1, quantize: true, noise_nT: 30}}\n"
      "tools:\n",
      tools, rate_hz);
  for (int i = 0; i < tools; ++i) {
    text += fmt::format(
        "  - id: acq-{:03d}\n    at_end: loop\n    program:\n"
        "      - {{inclination_deg: {:.1f}, azimuth_deg: {:.1f}, toolface_deg: {:.1f}, "
        "hold_s: 3600}}\n",
        i, 5.0 + std::fmod(i * 7.3, 80.0), static_cast<double>((i * 37) % 360),
        static_cast<double>((i * 53) % 360));
  }
  return text;
}

// The real acquisition service with `tools` simulated tools, this tool subscribed to count.
mwd::core::Result<AcquisitionResult> run_acquisition(const Context& ctx, int tools, int domain_id) {
  const Options& o = ctx.options;
  AcquisitionResult result;
  result.tools = tools;
  result.domain_id = domain_id;
  const std::string scenario = ctx.work_dir + "/acquisition-" + std::to_string(tools) + ".yaml";
  {
    std::ofstream out(scenario);
    out << scenario_yaml(tools, o.rate_hz);
    if (!out) return Status{StatusCode::kIoError, "cannot write " + scenario};
  }
  Services services;
  std::vector<std::string> args = bus_args(domain_id);
  args.insert(args.end(), {"--source", "simulator", "--scenario", scenario});
  if (auto s = services.start(ctx, "mwd-acquisition", args); !s.ok()) return s;
  std::atomic<std::uint64_t> received{0};
  auto made_bus = mwd::transport::make_fastdds_bus(own_bus_config(ctx, domain_id));
  if (!made_bus.ok()) {
    return Status{made_bus.status().code(), "bus: " + made_bus.status().message()};
  }
  std::unique_ptr<mwd::transport::MessageBus> bus = std::move(made_bus).value();
  auto made_subscription = bus->subscribe<mwd::transport::RawSampleMsg>(
      [&](const mwd::transport::RawSampleMsg&, const mwd::transport::ReceiveInfo&) { ++received; });
  if (!made_subscription.ok()) return made_subscription.status();
  std::unique_ptr<mwd::transport::Subscription> subscription = std::move(made_subscription).value();
  // Counted from the first sample on, for the seconds asked.
  const std::int64_t give_up = monotonic_ns() + static_cast<std::int64_t>(o.warmup_timeout_s * 1e9);
  while (received.load() == 0) {
    if (auto s = services.check_alive(); !s.ok()) return s;
    if (ctx.shutdown->stop_requested()) return Status{StatusCode::kIoError, "interrupted"};
    if (monotonic_ns() > give_up) {
      return Status{StatusCode::kIoError, "no raw sample from mwd-acquisition within " +
                                              fmt::format("{}", o.warmup_timeout_s) +
                                              " s; its log:\n" + services.logs()};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::uint64_t at_start = received.load();
  const std::int64_t t0 = monotonic_ns();
  const std::int64_t until = t0 + static_cast<std::int64_t>(o.acquisition_seconds * 1e9);
  while (monotonic_ns() < until) {
    if (auto s = services.check_alive(); !s.ok()) return s;
    if (ctx.shutdown->stop_requested()) return Status{StatusCode::kIoError, "interrupted"};
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  result.received = received.load() - at_start;
  result.seconds = static_cast<double>(monotonic_ns() - t0) / 1e9;
  result.received_per_s = static_cast<double>(result.received) / result.seconds;
  const auto memory = services.memory();
  if (const auto it = memory.find("mwd-acquisition"); it != memory.end()) {
    result.memory = it->second;
  }
  subscription.reset();
  bus.reset();
  if (auto s = services.stop_all(nullptr); !s.ok()) return s;
  return result;
}

nlohmann::json to_json(const LatencySummary& s) {
  return {{"count", s.count}, {"min", s.min_us},    {"mean", s.mean_us}, {"p50", s.p50_us},
          {"p99", s.p99_us},  {"p99_9", s.p999_us}, {"max", s.max_us}};
}

std::string profile_description(const Options& o) {
  return o.bus.qos_file.empty() ? "built-in (deploy/fastdds/mwd_single_host.xml: SHM + UDPv4)"
                                : o.bus.qos_file;
}

void print_report(const Context& ctx, const std::vector<RunResult>& runs,
                  const std::optional<AcquisitionResult>& acquisition,
                  const std::string& load_before, const std::string& load_after) {
  const Options& o = ctx.options;
  mwd::serial::SerialPortConfig line;
  line.baud = o.baud;
  std::cout << fmt::format(
      "{} {}: {} Hz per tool, {} s per run, phase {}, profiles {}\n"
      "serial line: pty, {} baud {}, frame time {:.1f} us; host: {} cores, load average {} "
      "before, {} after\n\n",
      kTool, MWD_VERSION, o.rate_hz, o.seconds, o.phase, profile_description(o), o.baud,
      mwd::serial::framing_name(line), mwd::serial::legacy_frame_seconds(line) * 1e6,
      std::thread::hardware_concurrency(), load_before, load_after);
  std::cout << fmt::format(
      "{:>5}  {:<11} {:>9} {:>7} {:>9} {:>5} {:>4} {:>9} {:>9} {:>9} {:>9} {:>10} {:>6}\n", "tools",
      "path", "published", "refused", "received", "lost", "dup", "p50 us", "p99 us", "p99.9 us",
      "max us", "samples/s", "p50 x");
  for (const RunResult& run : runs) {
    std::string ratio = "";
    if (run.path == PathKind::kRig) {
      for (const RunResult& other : runs) {
        if (other.path == PathKind::kRelay && other.tools == run.tools &&
            other.latency.p50_us > 0) {
          ratio = fmt::format("{:.2f}", run.latency.p50_us / other.latency.p50_us);
        }
      }
    }
    std::cout << fmt::format(
        "{:>5}  {:<11} {:>9} {:>7} {:>9} {:>5} {:>4} {:>9.1f} {:>9.1f} {:>9.1f} {:>9.1f} {:>10.1f} "
        "{:>6}\n",
        run.tools, path_name(run.path), run.totals.published, run.publish_errors,
        run.totals.received, run.totals.lost, run.totals.duplicates, run.latency.p50_us,
        run.latency.p99_us, run.latency.p999_us, run.latency.max_us, run.throughput_per_s, ratio);
    if (run.frames) {
      const auto& f = *run.frames;
      std::cout << fmt::format(
          "{:>5}  {:<11} {:>9} {:>7} {:>9} {:>5} {:>4} {:>9.1f} {:>9.1f} {:>9.1f} {:>9.1f} {:>10} "
          "{:>6}\n",
          run.tools, "rig frame", f.published, "", f.framed, f.missing, f.repeated,
          run.frame_latency.p50_us, run.frame_latency.p99_us, run.frame_latency.p999_us,
          run.frame_latency.max_us, "", "");
    }
  }
  std::cout << "\nrig: publish -> attitude at this tool through mwd-solver (every tool); relay: "
               "the same through mwd-bare-relay;\nrig frame: publish -> legacy frame read from "
               "the pty, gateway's tool only (lost = not framed);\np50 x = rig p50 / relay p50; "
               "samples/s = received / (last receive - first publish);\nrefused = writes the raw "
               "sample writer refused (not counted as published).\n";

  // Memory at the end of the largest run.
  const int largest = *std::max_element(o.tools.begin(), o.tools.end());
  std::cout << fmt::format("\nresident memory at the end of the {}-tool runs (KiB):\n", largest);
  std::cout << fmt::format("  {:<30} {:>9} {:>9}\n", "process", "VmRSS", "VmHWM");
  for (const RunResult& run : runs) {
    if (run.tools != largest) continue;
    for (const auto& [name, memory] : run.memory) {
      const std::string label = name == kTool ? name + " (" + path_name(run.path) + ")" : name;
      std::cout << fmt::format("  {:<30} {:>9} {:>9}\n", label, memory.rss_kib, memory.hwm_kib);
    }
  }
  if (acquisition) {
    std::cout << fmt::format(
        "  {:<30} {:>9} {:>9}   ({} simulated tools at {} Hz for {:.1f} s: {} samples "
        "received, {:.1f}/s)\n",
        "mwd-acquisition", acquisition->memory.rss_kib, acquisition->memory.hwm_kib,
        acquisition->tools, o.rate_hz, acquisition->seconds, acquisition->received,
        acquisition->received_per_s);
  }

  // The targets of the issue, as measured.
  std::cout << "\ntargets (rig path): p50 <= 2x relay p50, p99 < 1000 us, nothing lost\n";
  for (const RunResult& run : runs) {
    if (run.path != PathKind::kRig) continue;
    double relay_p50 = 0.0;
    for (const RunResult& other : runs) {
      if (other.path == PathKind::kRelay && other.tools == run.tools)
        relay_p50 = other.latency.p50_us;
    }
    const bool ratio_ok = relay_p50 > 0 && run.latency.p50_us <= 2.0 * relay_p50;
    const std::string refused =
        run.publish_errors == 0 ? "" : fmt::format(", {} writes REFUSED", run.publish_errors);
    std::cout << fmt::format(
        "  {:>3} tools: p50 ratio {}, p99 {}, lost {}{}\n", run.tools, ratio_ok ? "met" : "MISSED",
        run.latency.p99_us < 1000.0 ? "met" : "MISSED",
        run.totals.lost == 0 ? "none" : std::to_string(run.totals.lost), refused);
  }
}

nlohmann::json report_json(const Context& ctx, const std::vector<RunResult>& runs,
                           const std::optional<AcquisitionResult>& acquisition,
                           const std::string& load_before, const std::string& load_after) {
  const Options& o = ctx.options;
  mwd::serial::SerialPortConfig line;
  line.baud = o.baud;
  nlohmann::json json;
  json["tool"] = kTool;
  json["version"] = MWD_VERSION;
  json["settings"] = {
      {"rate_hz", o.rate_hz},  {"seconds", o.seconds},
      {"phase", o.phase},      {"profiles", profile_description(o)},
      {"baud", o.baud},        {"frame_time_us", mwd::serial::legacy_frame_seconds(line) * 1e6},
      {"drain_ms", o.drain_ms}};
  json["host"] = {{"cores", std::thread::hardware_concurrency()},
                  {"load_average_before", load_before},
                  {"load_average_after", load_after}};
  json["latency_unit"] = "us";
  json["runs"] = nlohmann::json::array();
  for (const RunResult& run : runs) {
    nlohmann::json entry = {{"tools", run.tools},
                            {"path", path_name(run.path)},
                            {"domain_id", run.domain_id},
                            {"published", run.totals.published},
                            {"received", run.totals.received},
                            {"lost", run.totals.lost},
                            {"duplicates", run.totals.duplicates},
                            {"unexpected", run.totals.unexpected},
                            {"publish_errors", run.publish_errors},
                            {"latency", to_json(run.latency)},
                            {"throughput_per_s", run.throughput_per_s},
                            {"max_publish_late_us", run.max_publish_late_us}};
    for (const RunResult& other : runs) {
      if (run.path == PathKind::kRig && other.path == PathKind::kRelay &&
          other.tools == run.tools && other.latency.p50_us > 0) {
        entry["p50_ratio_to_relay"] = run.latency.p50_us / other.latency.p50_us;
      }
    }
    if (run.frames) {
      entry["frames"] = {
          {"published", run.frames->published}, {"framed", run.frames->framed},
          {"missing", run.frames->missing},     {"repeated", run.frames->repeated},
          {"unmatched", run.frames->unmatched}, {"latency", to_json(run.frame_latency)}};
    }
    nlohmann::json memory = nlohmann::json::object();
    for (const auto& [name, m] : run.memory) {
      memory[name] = {{"vm_rss_kib", m.rss_kib}, {"vm_hwm_kib", m.hwm_kib}};
    }
    entry["memory"] = memory;
    entry["service_summaries"] = run.shutdown_lines;
    json["runs"].push_back(entry);
  }
  if (acquisition) {
    json["acquisition"] = {{"tools", acquisition->tools},
                           {"rate_hz", o.rate_hz},
                           {"seconds", acquisition->seconds},
                           {"received", acquisition->received},
                           {"received_per_s", acquisition->received_per_s},
                           {"vm_rss_kib", acquisition->memory.rss_kib},
                           {"vm_hwm_kib", acquisition->memory.hwm_kib}};
  }
  return json;
}

Status read_config_file(const std::string& path, Options& o) {
  auto root = mwd::runtime::load_yaml_file(path);
  if (!root.ok()) return root.status();
  if (!root->IsMap()) return {StatusCode::kInvalidArgument, path + ": must be a map"};
  if (auto s = mwd::runtime::reject_unknown_keys(
          *root,
          {"log_level", "bus", "tools", "seconds", "rate_hz", "phase", "bin_dir", "baud",
           "drain_ms", "warmup_timeout_s", "acquisition_seconds", "service_log_level", "json",
           "csv_dir", "work_dir", "keep_work_dir"},
          path);
      !s.ok()) {
    return s;
  }
  for (auto s :
       {mwd::runtime::read_optional(*root, "log_level", o.log_level, path),
        mwd::runtime::read_optional(*root, "tools", o.tools, path),
        mwd::runtime::read_optional(*root, "seconds", o.seconds, path),
        mwd::runtime::read_optional(*root, "rate_hz", o.rate_hz, path),
        mwd::runtime::read_optional(*root, "phase", o.phase, path),
        mwd::runtime::read_optional(*root, "bin_dir", o.bin_dir, path),
        mwd::runtime::read_optional(*root, "baud", o.baud, path),
        mwd::runtime::read_optional(*root, "drain_ms", o.drain_ms, path),
        mwd::runtime::read_optional(*root, "warmup_timeout_s", o.warmup_timeout_s, path),
        mwd::runtime::read_optional(*root, "acquisition_seconds", o.acquisition_seconds, path),
        mwd::runtime::read_optional(*root, "service_log_level", o.service_log_level, path),
        mwd::runtime::read_optional(*root, "json", o.json_path, path),
        mwd::runtime::read_optional(*root, "work_dir", o.work_dir, path),
        mwd::runtime::read_optional(*root, "keep_work_dir", o.keep_work_dir, path)}) {
    if (!s.ok()) return s;
  }
  if ((*root)["bus"]) {
    if (auto s = mwd::service::read_bus_config((*root)["bus"], o.bus, path + ": bus"); !s.ok()) {
      return s;
    }
    o.domain_given = o.domain_given || static_cast<bool>((*root)["bus"]["domain_id"]);
  }
  return {};
}

Status validate(Options& o, int runs) {
  if (o.tools.empty()) return {StatusCode::kInvalidArgument, "tools: give at least one count"};
  for (const int n : o.tools) {
    if (n < 1 || n > 1000) {
      return {StatusCode::kInvalidArgument, "tools: " + std::to_string(n) + " is not in 1..1000"};
    }
  }
  if (!(o.seconds > 0.0 && o.seconds <= 3600.0)) {
    return {StatusCode::kInvalidArgument, "seconds: must be in (0, 3600]"};
  }
  if (!(o.rate_hz > 0.0 && o.rate_hz <= 1000.0)) {
    return {StatusCode::kInvalidArgument, "rate_hz: must be in (0, 1000]"};
  }
  if (o.phase != "burst" && o.phase != "spread") {
    return {StatusCode::kInvalidArgument, "phase: burst | spread, not '" + o.phase + "'"};
  }
  if (auto s = mwd::serial::check_baud(o.baud); !s.ok()) return s;
  if (o.drain_ms < 0) return {StatusCode::kInvalidArgument, "drain_ms: must be >= 0"};
  if (!(o.warmup_timeout_s > 0.0)) {
    return {StatusCode::kInvalidArgument, "warmup_timeout_s: must be > 0"};
  }
  if (!(o.acquisition_seconds >= 0.0)) {
    return {StatusCode::kInvalidArgument, "acquisition_seconds: must be >= 0"};
  }
  const mwd::transport::FastDdsBusConfig defaults;
  if (o.bus.participant_profile != defaults.participant_profile || !o.bus.writer_profiles.empty() ||
      !o.bus.reader_profiles.empty()) {
    return {StatusCode::kInvalidArgument,
            "bus: only domain_id and qos_file apply (the services run with their default "
            "profile names)"};
  }
  if (!o.bus.qos_file.empty()) {
    if (!std::ifstream(o.bus.qos_file).good()) {
      return {StatusCode::kIoError, "cannot read Fast DDS profiles file '" + o.bus.qos_file + "'"};
    }
    o.bus.qos_file = std::filesystem::absolute(o.bus.qos_file).string();
  }
  if (!o.domain_given) {
    // A private range per invocation, so concurrent runs and tests on this host stay apart.
    o.bus.domain_id = 100 + static_cast<int>(::getpid() % 100);
  }
  if (o.bus.domain_id < 0 || o.bus.domain_id + runs - 1 > mwd::transport::kMaxDomainId) {
    return {StatusCode::kInvalidArgument,
            fmt::format("domain id: {} runs need ids {}..{}, beyond {}", runs, o.bus.domain_id,
                        o.bus.domain_id + runs - 1, mwd::transport::kMaxDomainId)};
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  // First, before any thread starts.
  mwd::service::ServiceApp service_app{
      kTool,
      "Pipeline latency of the rig's real processes. Publishes raw samples of N tools at the "
      "sample rate, runs mwd-solver and mwd-gateway (serial line on a pty) and measures "
      "publish -> attitude and publish -> legacy frame; then the same through mwd-bare-relay, a "
      "bare Fast DDS two-hop relay of the same message size. Prints p50/p99/p99.9/max, "
      "throughput and losses per N, resident memory of each service at the largest N (and of "
      "mwd-acquisition with that many simulated tools). Flags override the config file "
      "(keys: the flags' long names with underscores, and bus)."};
  CLI::App& app = service_app.cli();
  Options flags;
  app.add_option("--tools", flags.tools, "tool counts, one run pair each (default 1,10,100)")
      ->delimiter(',');
  app.add_option("--seconds", flags.seconds, "measured seconds per run (default 10)");
  app.add_option("--rate-hz", flags.rate_hz, "samples per second per tool (default 100)");
  app.add_option("--phase", flags.phase,
                 "burst: every tool at each tick, as mwd-acquisition does (default); spread: "
                 "tools staggered over the period");
  app.add_option("--bin-dir", flags.bin_dir,
                 "where mwd-solver, mwd-gateway, mwd-acquisition and mwd-bare-relay are "
                 "(default: this executable's directory)");
  app.add_option("--baud", flags.baud, "the gateway's line rate (default 921600)");
  app.add_option("--drain-ms", flags.drain_ms,
                 "after the last publish, wait up to this long for stragglers (default 2000)");
  app.add_option("--warmup-timeout-s", flags.warmup_timeout_s,
                 "give up when a service has not answered within this (default 30)");
  app.add_option("--acquisition-seconds", flags.acquisition_seconds,
                 "run mwd-acquisition this long for its memory (default 5; 0: skip)");
  app.add_option("--service-log-level", flags.service_log_level,
                 "--log-level passed to the services (default info)");
  app.add_option("--json", flags.json_path, "also write the results as JSON to this file");
  app.add_option("--csv-dir", flags.csv_dir,
                 "also write every sample (tool, sequence, publish_ns, latency_ns; -1 = lost) "
                 "to <path>-<tools>.csv here, per run");
  app.add_option("--work-dir", flags.work_dir,
                 "for the services' logs and log stores (default: a new directory under "
                 "$TMPDIR, removed at the end unless --keep-work-dir or a failure)");
  app.add_flag("--keep-work-dir", flags.keep_work_dir, "keep the work directory");
  mwd::service::add_bus_options(app, flags.bus);
  if (auto code = service_app.parse(argc, argv)) return *code;

  // The file first, then the flags given over it.
  Options o;
  if (const std::string& config_path = service_app.config_path(); !config_path.empty()) {
    if (auto s = read_config_file(config_path, o); !s.ok())
      return fail(kExitBadConfig, s.message());
  }
  auto given = [&](const char* name) { return app.count(name) > 0; };
  if (given("--tools")) o.tools = flags.tools;
  if (given("--seconds")) o.seconds = flags.seconds;
  if (given("--rate-hz")) o.rate_hz = flags.rate_hz;
  if (given("--phase")) o.phase = flags.phase;
  if (given("--bin-dir")) o.bin_dir = flags.bin_dir;
  if (given("--baud")) o.baud = flags.baud;
  if (given("--drain-ms")) o.drain_ms = flags.drain_ms;
  if (given("--warmup-timeout-s")) o.warmup_timeout_s = flags.warmup_timeout_s;
  if (given("--acquisition-seconds")) o.acquisition_seconds = flags.acquisition_seconds;
  if (given("--service-log-level")) o.service_log_level = flags.service_log_level;
  if (given("--json")) o.json_path = flags.json_path;
  if (given("--csv-dir")) o.csv_dir = flags.csv_dir;
  if (given("--work-dir")) o.work_dir = flags.work_dir;
  if (given("--keep-work-dir")) o.keep_work_dir = true;
  if (given("--domain-id")) {
    o.bus.domain_id = flags.bus.domain_id;
    o.domain_given = true;
  }
  if (given("--qos-file")) o.bus.qos_file = flags.bus.qos_file;
  const int runs = 2 * static_cast<int>(o.tools.size()) + (o.acquisition_seconds > 0 ? 1 : 0);
  if (auto s = validate(o, runs); !s.ok()) return fail(kExitBadConfig, s.message());

  // The publisher (this thread) wakes within 1 us of its deadlines, not the default 50 us.
  ::prctl(PR_SET_TIMERSLACK, 1000UL);
  auto logger = service_app.make_logger(o.log_level);
  if (!logger.ok()) return fail(kExitBadConfig, logger.status().message());

  Context ctx;
  ctx.options = o;
  ctx.logger = *logger;
  ctx.shutdown = &service_app.shutdown();
  ctx.bin_dir = o.bin_dir.empty() ? own_directory() : o.bin_dir;
  for (const char* name : {"mwd-solver", "mwd-gateway", "mwd-bare-relay", "mwd-acquisition"}) {
    const std::string exe = ctx.bin_dir + "/" + name;
    if (::access(exe.c_str(), X_OK) != 0) {
      return fail(kExitFailure, "cannot execute " + exe + ": " + std::strerror(errno) +
                                    " (build it, or pass --bin-dir)");
    }
  }
  bool made_work_dir = false;
  if (o.work_dir.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/mwd-latency-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      return fail(kExitFailure,
                  "cannot create a work directory " + pattern + ": " + std::strerror(errno));
    }
    ctx.work_dir = pattern;
    made_work_dir = true;
  } else {
    std::error_code error;
    std::filesystem::create_directories(o.work_dir, error);
    if (error) return fail(kExitFailure, "cannot create " + o.work_dir + ": " + error.message());
    ctx.work_dir = std::filesystem::absolute(o.work_dir).string();
  }

  const std::string load_before = load_average();
  std::vector<RunResult> results;
  std::optional<AcquisitionResult> acquisition;
  int domain = o.bus.domain_id;
  std::string failure;
  for (const int n : o.tools) {
    for (const PathKind path : {PathKind::kRig, PathKind::kRelay}) {
      ctx.logger->info("{} run, {} tools, domain {}: {} s", path_name(path), n, domain, o.seconds);
      auto run = run_path(ctx, path, n, domain++);
      if (!run.ok()) {
        failure =
            fmt::format("{} run with {} tools: {}", path_name(path), n, run.status().message());
        break;
      }
      ctx.logger->info("  p50 {:.1f} us, p99 {:.1f} us, lost {}", run->latency.p50_us,
                       run->latency.p99_us, run->totals.lost);
      results.push_back(std::move(run).value());
    }
    if (!failure.empty()) break;
  }
  if (failure.empty() && o.acquisition_seconds > 0) {
    const int largest = *std::max_element(o.tools.begin(), o.tools.end());
    ctx.logger->info("mwd-acquisition, {} tools, domain {}: {} s", largest, domain,
                     o.acquisition_seconds);
    auto run = run_acquisition(ctx, largest, domain);
    if (run.ok()) {
      acquisition = std::move(run).value();
    } else {
      failure = "acquisition run: " + run.status().message();
    }
  }
  if (!failure.empty()) {
    return fail(kExitFailure, failure + "\n(service logs kept in " + ctx.work_dir + ")");
  }
  const std::string load_after = load_average();

  print_report(ctx, results, acquisition, load_before, load_after);
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path, std::ios::trunc);
    out << report_json(ctx, results, acquisition, load_before, load_after).dump(2) << "\n";
    if (!out) return fail(kExitFailure, "cannot write " + o.json_path);
  }
  if (made_work_dir && !o.keep_work_dir) {
    std::error_code error;
    std::filesystem::remove_all(ctx.work_dir, error);
  } else {
    std::cout << "service logs and log stores: " << ctx.work_dir << "\n";
  }
  return 0;
}
