#pragma once
// One measured run of mwd-pipeline-latency: the rig path (mwd-solver and mwd-gateway, serial
// line on a pty) or the relay path (mwd-bare-relay) for N tools, and the run of the real
// mwd-acquisition for its resident memory.
//
// Failures: a run fails (kIoError) when a service cannot start, exits early or does not answer
// within warmup_timeout_s (the message carries the services' logs), when it is interrupted,
// when a service does not stop cleanly or when the CSV cannot be written; bus errors as the bus
// reports them.

#include <spdlog/logger.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "child_process.hpp"
#include "latency_options.hpp"
#include "latency_stats.hpp"
#include "mwd/core/status.hpp"
#include "mwd/runtime/shutdown.hpp"
#include "udp_counters.hpp"

namespace mwd::bench {

enum class PathKind { kRig, kRelay };
inline const char* path_name(PathKind path) {
  return path == PathKind::kRig ? "rig" : "relay";
}

struct RunResult {
  int tools = 0;
  PathKind path = PathKind::kRig;
  bool secured = false;  // DDS Security on (every participant with its own identity)
  int domain_id = 0;
  // From starting the services to tool 0's first attitude back (and, on the rig, its first
  // frame): discovery, and with security the handshakes, included.
  double first_answer_ms = 0.0;
  SampleLedger::Totals totals;
  LatencySummary latency;
  std::uint64_t publish_errors = 0;
  double measured_s = 0.0;
  double throughput_per_s = 0.0;
  double max_publish_late_us = 0.0;
  std::optional<FrameTimeline::Totals> frames;
  LatencySummary frame_latency;
  std::map<std::string, ProcessMemory> memory;
  // CPU used over the measured window, in % of one core, per process (this tool's own too).
  std::map<std::string, double> cpu_percent;
  std::map<std::string, std::string> shutdown_lines;  // each service's last summary line
  // UDP counted by the kernel from the window's start to the end of the drain, per network
  // namespace (one per host; labelled by the processes in it).
  std::map<std::string, UdpCounters> udp;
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

// One measured run of `tools` tools over `path`, secured when ctx.options.bus.security_dir is set.
core::Result<RunResult> run_path(const Context& ctx, PathKind path, int tools, int domain_id);

// The real acquisition service with `tools` simulated tools, this tool subscribed to count.
core::Result<AcquisitionResult> run_acquisition(const Context& ctx, int tools, int domain_id);

}  // namespace mwd::bench
