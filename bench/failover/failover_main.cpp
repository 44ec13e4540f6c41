// mwd-failover-bench: how long readers go without attitudes when the primary solver dies.
//
// Runs a standby mwd-solver (strength 10) and, cycle after cycle, a primary (strength 20) on a
// private domain with exclusive ownership (docs/RIG.md), both solving the raw samples this tool
// publishes at --rate-hz. Each cycle waits until the primary owns the tool's attitudes, kills it
// with SIGKILL, and measures the time from the kill to this tool's reader receiving the
// standby's first attitude; then it waits out the dead participant's lease and starts the
// primary again (which takes over: failback). Reports p50/p99/max over the cycles, and how many
// of the standby's solutions the live reader dropped at each switch (the window the gateway's
// catch-up reads from the standby's history). A benchmark, not a test: docs/BENCHMARKS.md.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "child_process.hpp"
#include "latency_stats.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "tool_simulator.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using mwd::transport::WriterId;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// What the tool's reader saw: each solver's attitude writer (from their health), and per cycle
// the first attitude of the standby after the kill.
class Observer {
 public:
  void on_health(const mwd::transport::ServiceHealthMsg& h) {
    const auto at = h.detail.find("attitude_writer=");
    if (at == std::string::npos) return;
    std::istringstream rest(h.detail.substr(at + 16));
    std::string id;
    rest >> id;
    const std::lock_guard<std::mutex> lock(mutex_);
    writer_of_[h.service] = id;
  }
  void on_attitude(const mwd::transport::AttitudeMsg& a, const mwd::transport::ReceiveInfo& info) {
    const std::int64_t t = now_ns();
    const std::string writer = mwd::transport::to_string(info.writer);
    const std::lock_guard<std::mutex> lock(mutex_);
    last_writer_ = writer;
    if (writer == watched_ && kill_ns_ != 0 && first_ns_ == 0 && t >= kill_ns_) {
      first_ns_ = t;
      first_sequence_ = a.sequence;
    } else if (writer != watched_) {
      last_other_sequence_ = a.sequence;
    }
  }
  std::string writer_of(const std::string& service) {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto it = writer_of_.find(service);
    return it == writer_of_.end() ? std::string() : it->second;
  }
  std::string last_writer() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return last_writer_;
  }
  void arm(const std::string& standby, std::int64_t kill_ns) {
    const std::lock_guard<std::mutex> lock(mutex_);
    watched_ = standby;
    kill_ns_ = kill_ns;
    first_ns_ = 0;
  }
  // Kill to the standby's first attitude, ns (0: not yet); the sequences either side.
  std::int64_t failover_ns(std::uint64_t& last_primary, std::uint64_t& first_standby) {
    const std::lock_guard<std::mutex> lock(mutex_);
    last_primary = last_other_sequence_;
    first_standby = first_sequence_;
    return first_ns_ == 0 ? 0 : first_ns_ - kill_ns_;
  }
  void forget_service(const std::string& service) {
    const std::lock_guard<std::mutex> lock(mutex_);
    writer_of_.erase(service);
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::string> writer_of_;
  std::string last_writer_, watched_;
  std::int64_t kill_ns_ = 0, first_ns_ = 0;
  std::uint64_t first_sequence_ = 0, last_other_sequence_ = 0;
};

template <typename Condition>
bool wait_until(Condition condition, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return condition();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mwd-failover-bench: SIGKILL the primary solver, time the standby's takeover"};
  int cycles = 20;
  double rate_hz = 100.0;
  int domain_id = 100 + static_cast<int>(getpid() % 100);
  std::string qos_file = std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/mwd_test_loopback.xml";
  std::string bin_dir = std::filesystem::path(argv[0]).parent_path().string();
  std::string work_dir;
  app.add_option("--cycles", cycles, "failovers to measure")->check(CLI::Range(1, 1000));
  app.add_option("--rate-hz", rate_hz, "raw samples per second")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--domain-id", domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--qos-file", qos_file,
                 "Fast DDS profiles (default: the UDP loopback test profile; shared memory "
                 "loses data across a SIGKILL restart, docs/RIG.md)")
      ->check(CLI::ExistingFile);
  app.add_option("--bin-dir", bin_dir, "where mwd-solver is (default: beside this tool)");
  app.add_option("--work-dir", work_dir, "the solvers' configs and logs (default: a new mktemp)");
  CLI11_PARSE(app, argc, argv);
  if (work_dir.empty()) {
    std::string pattern = (std::filesystem::temp_directory_path() / "mwd-failover-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      std::fprintf(stderr, "cannot make a work directory\n");
      return 1;
    }
    work_dir = pattern;
  }

  mwd::transport::FastDdsBusConfig bus_config;
  bus_config.domain_id = domain_id;
  bus_config.qos_file = qos_file;
  bus_config.participant_name = "mwd-failover-bench";
  bus_config.exclusive_ownership = true;
  auto bus = mwd::transport::make_fastdds_bus(bus_config);
  if (!bus.ok()) {
    std::fprintf(stderr, "bus: %s\n", bus.status().message().c_str());
    return 1;
  }
  Observer observer;
  auto health = (*bus)->subscribe<mwd::transport::ServiceHealthMsg>(
      [&](const mwd::transport::ServiceHealthMsg& h, const mwd::transport::ReceiveInfo&) {
        observer.on_health(h);
      });
  auto attitudes = (*bus)->subscribe<mwd::transport::AttitudeMsg>(
      [&](const mwd::transport::AttitudeMsg& a, const mwd::transport::ReceiveInfo& info) {
        observer.on_attitude(a, info);
      });
  auto writer = (*bus)->writer<mwd::transport::RawSampleMsg>();
  if (!health.ok() || !attitudes.ok() || !writer.ok()) {
    std::fprintf(stderr, "cannot make the tool's endpoints\n");
    return 1;
  }

  // The raw samples, at absolute deadlines.
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    mwd::bench::ToolSimulator tool(0);
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
    auto next = Clock::now();
    for (std::uint64_t seq = 0; !stop; ++seq) {
      mwd::transport::RawSampleMsg msg = tool.sample(seq);
      msg.t_sample_ns = mwd::runtime::wall_clock_ns();
      (void)(*writer)->write(msg);
      next += period;
      std::this_thread::sleep_until(next);
    }
  });

  const auto start_solver = [&](const std::string& name, int strength, int generation) {
    const std::string config = work_dir + "/" + name + ".yaml";
    std::ofstream(config) << "bus:\n  ownership: exclusive\n  ownership_strength: " << strength
                          << "\nsolver:\n  instance_name: " << name
                          << "\n  health_interval_ms: 100\n";
    return mwd::bench::ChildProcess::start(
        name,
        {bin_dir + "/mwd-solver", "--config", config, "--domain-id", std::to_string(domain_id),
         "--qos-file", qos_file, "--ref-field-nt", "50000", "--ref-dip-deg", "60"},
        work_dir + "/" + name + "-" + std::to_string(generation) + ".log");
  };
  auto standby_process = start_solver("solver-standby", 10, 0);
  if (!standby_process.ok()) {
    std::fprintf(stderr, "%s\n", standby_process.status().message().c_str());
    return 1;
  }
  int status = 0;
  std::vector<std::int64_t> failovers_ns;
  std::vector<std::int64_t> dropped;
  std::printf("cycle  failover_ms  last_primary_seq  first_standby_seq\n");
  for (int cycle = 0; cycle < cycles && status == 0; ++cycle) {
    observer.forget_service("solver-primary");
    auto primary = start_solver("solver-primary", 20, cycle);
    if (!primary.ok()) {
      std::fprintf(stderr, "%s\n", primary.status().message().c_str());
      status = 1;
      break;
    }
    std::string primary_id, standby_id;
    // The primary owns the tool: its attitudes are what the reader gets.
    if (!wait_until(
            [&] {
              primary_id = observer.writer_of("solver-primary");
              standby_id = observer.writer_of("solver-standby");
              return !primary_id.empty() && !standby_id.empty() &&
                     observer.last_writer() == primary_id;
            },
            30s)) {
      std::fprintf(stderr, "cycle %d: the primary never took over\n%s", cycle,
                   (*primary)->log_tail().c_str());
      status = 1;
      break;
    }
    std::this_thread::sleep_for(1s);  // steady state
    observer.arm(standby_id, now_ns());
    kill((*primary)->pid(), SIGKILL);
    std::uint64_t last_primary = 0, first_standby = 0;
    if (!wait_until([&] { return observer.failover_ns(last_primary, first_standby) != 0; }, 10s)) {
      std::fprintf(stderr, "cycle %d: no attitude of the standby within 10 s\n", cycle);
      status = 1;
      break;
    }
    const std::int64_t ns = observer.failover_ns(last_primary, first_standby);
    failovers_ns.push_back(ns);
    dropped.push_back(static_cast<std::int64_t>(first_standby) -
                      static_cast<std::int64_t>(last_primary) - 1);
    std::printf("%5d  %11.1f  %16llu  %17llu\n", cycle, static_cast<double>(ns) * 1e-6,
                static_cast<unsigned long long>(last_primary),
                static_cast<unsigned long long>(first_standby));
    std::fflush(stdout);
    (void)(*primary)->stop(1000ms);  // reaps the killed process
    // A killed participant is forgotten after its 3 s lease; a primary restarted on its ports
    // before then receives nothing (docs/RIG.md).
    std::this_thread::sleep_for(3500ms);
  }
  stop = true;
  publisher.join();
  (void)(*standby_process)->stop();
  if (!failovers_ns.empty()) {
    const mwd::bench::LatencySummary s = mwd::bench::summarize(failovers_ns);
    std::sort(dropped.begin(), dropped.end());
    std::printf(
        "\nfailover (SIGKILL of the primary -> the standby's first attitude at the reader), "
        "%zu cycles at %.0f Hz:\n  p50 %.1f ms  p99 %.1f ms  min %.1f ms  max %.1f ms\n"
        "solutions the live reader dropped at the switch (read back from the standby's "
        "history by the gateway): median %lld, max %lld\n",
        s.count, rate_hz, s.p50_us / 1000.0, s.p99_us / 1000.0, s.min_us / 1000.0,
        s.max_us / 1000.0, static_cast<long long>(dropped[dropped.size() / 2]),
        static_cast<long long>(dropped.back()));
  }
  std::printf("logs: %s\n", work_dir.c_str());
  return status;
}
