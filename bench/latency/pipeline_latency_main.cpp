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
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/fmt/fmt.h>

#include "latency_options.hpp"
#include "latency_report.hpp"
#include "latency_run.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace {

using mwd::bench::AcquisitionResult;
using mwd::bench::add_launcher;
using mwd::bench::Context;
using mwd::bench::kTool;
using mwd::bench::load_average;
using mwd::bench::Options;
using mwd::bench::path_name;
using mwd::bench::PathKind;
using mwd::bench::print_report;
using mwd::bench::read_config_file;
using mwd::bench::report_json;
using mwd::bench::run_acquisition;
using mwd::bench::run_path;
using mwd::bench::RunResult;
using mwd::bench::validate;

constexpr int kExitFailure = mwd::service::kExitFailure;
constexpr int kExitBadConfig = mwd::service::kExitUsage;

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
  app.add_flag("--compare-plain", flags.compare_plain,
               "with --security-dir: run every tool count and path plain too, each plain run "
               "just before its secured one, and report them side by side");
  std::vector<std::string> launcher_flags;
  app.add_option(
      "--launcher", launcher_flags,
      "SERVICE=COMMAND: start SERVICE (mwd-solver, mwd-gateway, mwd-bare-relay, "
      "mwd-acquisition) through COMMAND's words, split at blanks, e.g. "
      "'mwd-solver=tests/hosts/netns.sh exec NS' to run it on another host; COMMAND must "
      "exec the service (same pid). Repeatable (bench/latency/across-hosts.sh uses it)");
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
  if (given("--compare-plain")) o.compare_plain = true;
  for (const std::string& spec : launcher_flags) {
    if (auto s = add_launcher(spec, o); !s.ok()) return fail(kExitBadConfig, s.message());
  }
  if (given("--domain-id")) {
    o.bus.domain_id = flags.bus.domain_id;
    o.domain_given = true;
  }
  if (given("--qos-file")) o.bus.qos_file = flags.bus.qos_file;
  if (given("--security-dir")) o.bus.security_dir = flags.bus.security_dir;
  const int runs = (o.compare_plain ? 4 : 2) * static_cast<int>(o.tools.size()) +
                   (o.acquisition_seconds > 0 ? 1 : 0);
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
  for (const std::string& name : mwd::bench::service_names()) {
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
  // With --compare-plain, each secured run follows its plain twin, so both see the same load.
  std::vector<bool> security_modes{!o.bus.security_dir.empty()};
  if (o.compare_plain) security_modes = {false, true};
  for (const int n : o.tools) {
    for (const PathKind path : {PathKind::kRig, PathKind::kRelay}) {
      for (const bool secured : security_modes) {
        Context run_ctx = ctx;
        if (!secured) run_ctx.options.bus.security_dir.clear();
        const char* mode = secured ? "secured" : "plain";
        ctx.logger->info("{} run ({}), {} tools, domain {}: {} s", path_name(path), mode, n, domain,
                         o.seconds);
        auto run = run_path(run_ctx, path, n, domain++);
        if (!run.ok()) {
          failure = fmt::format("{} run ({}) with {} tools: {}", path_name(path), mode, n,
                                run.status().message());
          break;
        }
        ctx.logger->info("  p50 {:.1f} us, p99 {:.1f} us, lost {}, first answer {:.0f} ms",
                         run->latency.p50_us, run->latency.p99_us, run->totals.lost,
                         run->first_answer_ms);
        results.push_back(std::move(run).value());
      }
      if (!failure.empty()) break;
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
