#include "latency_run.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>
#include <vector>

#include <spdlog/fmt/fmt.h>

#include "frame_reader.hpp"
#include "latency_services.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "tool_simulator.hpp"

namespace mwd::bench {

using core::Status;
using core::StatusCode;

namespace {

// Samples of tool 0 published after both ends first answered, before measuring starts.
constexpr int kWarmupExtraSamples = 20;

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

std::vector<std::string> bus_args(int domain_id) {
  return {"--domain-id", std::to_string(domain_id)};
}

mwd::transport::FastDdsBusConfig own_bus_config(const Context& ctx, int domain_id) {
  mwd::transport::FastDdsBusConfig config = ctx.options.bus;
  config.domain_id = domain_id;
  config.participant_name = kTool;
  config.security_identity = kTool;  // secured: the mwd-pipeline-latency identity of mwd-pki
  config.logger = ctx.logger;
  return config;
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

}  // namespace

core::Result<RunResult> run_path(const Context& ctx, PathKind path, int tools, int domain_id) {
  const Options& o = ctx.options;
  RunResult result;
  result.tools = tools;
  result.path = path;
  result.domain_id = domain_id;
  result.secured = !o.bus.security_dir.empty();
  const std::string frame_tool = mwd::bench::tool_id_of(0);
  const std::int64_t services_started_ns = monotonic_ns();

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
  // On every way out: this tool's reader, then the services, then this tool's writer. Fast DDS
  // 2.9 deletes a writer's changes one at a time under the lock its periodic heartbeat takes,
  // and a heartbeat to a reader still matched walks the writer's whole history: with 100 tools a
  // writer deleted while the other side's reader was still there was starved for minutes (the
  // tool did not end on SIGTERM, a service had to be killed).
  struct StopInOrder {
    std::unique_ptr<mwd::transport::Subscription>& subscription;
    Services& services;
    ~StopInOrder() {
      subscription.reset();
      (void)services.stop_all(nullptr);
    }
  } stop_in_order{subscription, services};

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
      if (extra < 0 && answered) {
        result.first_answer_ms = static_cast<double>(monotonic_ns() - services_started_ns) / 1e6;
      }
      if (extra >= 0 || answered) ++extra;
    }
  }

  // The measured window: every tool from this sequence on.
  const std::uint64_t first = sequence;
  const auto ticks = static_cast<std::uint64_t>(std::llround(o.seconds * o.rate_hz));
  ledger = std::make_unique<SampleLedger>(tool_ids, first, ticks);
  timeline.start_window(first);
  ledger_ptr.store(ledger.get(), std::memory_order_release);
  std::map<std::string, pid_t> processes = services.pids();
  processes[kTool] = ::getpid();
  const auto udp_at_start = mwd::bench::udp_by_namespace(processes);
  const std::map<std::string, double> cpu_at_start = services.cpu_seconds();
  const auto own_cpu_at_start = mwd::bench::read_process_cpu_seconds(::getpid());
  const std::int64_t window_start_ns = monotonic_ns();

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

  // CPU over the publishing window (the drain that follows is mostly idle).
  {
    const double window_s = static_cast<double>(monotonic_ns() - window_start_ns) / 1e9;
    for (const auto& [name, seconds] : services.cpu_seconds()) {
      if (const auto it = cpu_at_start.find(name); it != cpu_at_start.end() && window_s > 0) {
        result.cpu_percent[name] = 100.0 * (seconds - it->second) / window_s;
      }
    }
    const auto own_cpu = mwd::bench::read_process_cpu_seconds(::getpid());
    if (own_cpu.ok() && own_cpu_at_start.ok() && window_s > 0) {
      result.cpu_percent[kTool] = 100.0 * (*own_cpu - *own_cpu_at_start) / window_s;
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
  result.udp = mwd::bench::udp_difference(mwd::bench::udp_by_namespace(processes), udp_at_start);
  result.memory = services.memory();
  if (auto own = mwd::bench::read_process_memory(::getpid()); own.ok()) {
    result.memory[kTool] = *own;
  }

  // Tear down as above (StopInOrder), then the frame reader and the pty.
  ledger_ptr.store(nullptr);
  subscription.reset();
  const Status stopped = services.stop_all(&result.shutdown_lines);
  writer.reset();
  bus.reset();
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

core::Result<AcquisitionResult> run_acquisition(const Context& ctx, int tools, int domain_id) {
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

}  // namespace mwd::bench
