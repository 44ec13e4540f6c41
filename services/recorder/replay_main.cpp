// mwd-replay: publishes the messages of an MCAP file on the rig's topics, with their types and
// the rig's QoS: original timing, scaled by --rate, or as fast as possible. Damaged files are
// replayed as far as they can be read, and the damage is reported.
#include <time.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/recorder/dds_replayer.hpp"
#include "mwd/recorder/recorder_config.hpp"
#include "mwd/recorder/replay_plan.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/runtime/peer_text.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"

namespace {

constexpr const char* kDescription = R"(Replays an MCAP file onto the rig's DDS topics: each
channel of a rig topic is published with the rig's type and writer QoS profile; send times
follow the recorded log times (t0 + (log_time - first log_time) / rate, from absolute
deadlines, so pacing does not drift). A channel of an unknown schema is refused and the rest
replayed; a truncated or damaged file is replayed as far as it can be read.)";

const std::vector<mwd::service::ExitCodeNote> kNotes{
    {mwd::service::kExitOk, "everything was replayed"},
    {mwd::service::kExitFailure, "the file is not MCAP or nothing in it can be replayed"},
    {mwd::service::kExitIncomplete,
     "some of the file could not be replayed (damage, refused channels, failed sends: all "
     "reported)"}};

// Sleeps until a monotonic deadline, waking every 100 ms to notice a stop; false on a stop.
bool sleep_until(std::int64_t deadline_ns, mwd::runtime::ShutdownSignal& shutdown) {
  constexpr std::int64_t kSlice = 100'000'000;
  for (;;) {
    const std::int64_t left = deadline_ns - mwd::runtime::monotonic_ns();
    if (left <= 0) return !shutdown.stop_requested();
    if (left > kSlice) {
      if (shutdown.wait_for(std::chrono::milliseconds(kSlice / 1'000'000 - 10))) return false;
      continue;
    }
    // The last stretch on an absolute deadline: no error builds up from sleep overshoot.
    timespec until{static_cast<time_t>(deadline_ns / 1'000'000'000),
                   static_cast<long>(deadline_ns % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
    }
    return !shutdown.stop_requested();
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  using service::kExitFailure;
  using service::kExitIncomplete;
  using service::kExitUsage;
  // First, before any thread starts.
  service::ServiceApp service_app{"mwd-replay", kDescription, kNotes};
  service::BusOptions bus_options{service_app};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](int code, const std::string& message) {
    return service_app.fail(code, message);
  };
  std::string input, timing_report;
  std::vector<std::string> topics;
  std::optional<double> rate, start_offset_s, duration_s, wait_for_readers_s, ack_timeout_s;
  bool as_fast_as_possible = false, loop = false, progress = false;
  app.add_option("input", input, "the MCAP file")->required();
  app.add_option("--topic", topics, "replay only this topic (repeatable)");
  app.add_option("--rate", rate, "time scale: 2 = twice as fast; 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--as-fast-as-possible", as_fast_as_possible, "no pacing (same as --rate 0)");
  app.add_option("--start-offset-s", start_offset_s, "skip this much log time from the start")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration-s", duration_s, "replay this much log time (default: to the end)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--loop", loop, "start again at the end, until stopped");
  app.add_option("--wait-for-readers-s", wait_for_readers_s,
                 "before the first message, wait up to S s for a reader on every topic (default 5)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ack-timeout-s", ack_timeout_s,
                 "at the end, wait up to S s for readers to acknowledge (default 10)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--progress", progress, "a line per second on stderr: sent, position / duration");
  app.add_option("--timing-report", timing_report,
                 "write log_time_ns,scheduled_ns,actual_ns per message (CSV; ns from the start)");
  if (auto code = service_app.parse(argc, argv)) return *code;

  recorder::ReplayConfig config;
  transport::FastDdsBusConfig& bus_config = bus_options.config();
  if (auto s = service_app.load_config([&](const YAML::Node& root) {
        return recorder::read_replay_config(root, config, service_app.config_path());
      });
      !s.ok()) {
    return fail(kExitUsage, s.message());
  }
  if (!topics.empty()) config.topics = topics;
  if (rate) config.rate = *rate;
  if (as_fast_as_possible) config.rate = 0.0;
  if (start_offset_s) config.start_offset_s = *start_offset_s;
  if (duration_s) config.duration_s = *duration_s;
  if (loop) config.loop = true;
  if (wait_for_readers_s) config.wait_for_readers_s = *wait_for_readers_s;
  if (ack_timeout_s) config.ack_timeout_s = *ack_timeout_s;
  if (progress) config.progress = true;
  if (auto s = recorder::validate_replay_config(config); !s.ok()) {
    return fail(kExitUsage, s.message());
  }
  auto logger = service_app.make_logger(config.log_level);
  if (!logger.ok()) return fail(kExitUsage, logger.status().message());
  auto log = logger.value();

  auto opened = mcap::Reader::open(input);
  if (!opened.ok()) return fail(kExitFailure, opened.status().message());
  mcap::Reader reader = std::move(opened).value();
  const mcap::FileInfo& info = reader.info();
  bool incomplete = false;
  std::size_t problems_reported = 0;
  const auto report_problems = [&] {
    const auto& problems = reader.problems();
    for (; problems_reported < problems.size(); ++problems_reported) {
      log->error("{}: {}", input, runtime::escape_for_log(problems[problems_reported]));
      incomplete = true;
    }
  };
  log->info("{}: {} message(s) on {} channel(s){}", input, info.message_count, info.channels.size(),
            info.has_summary ? "" : " (no summary: scanned)");
  report_problems();

  const std::set<std::string> filter(config.topics.begin(), config.topics.end());
  if (auto missing = recorder::unmatched_topics(info, filter); !missing.empty()) {
    std::string names;
    for (const auto& m : missing) names += " " + m;
    return fail(kExitUsage, "--topic names no channel of " + input + ":" + names);
  }

  const recorder::ReplayWindow window =
      recorder::replay_window(info, config.start_offset_s, config.duration_s);
  if (info.message_count > 0 && window.start_ns > info.end_time_ns) {
    return fail(kExitUsage, "--start-offset-s " + std::to_string(config.start_offset_s) +
                                " is past the end of " + input);
  }
  auto replayer = recorder::DdsReplayer::create(bus_config);
  if (!replayer.ok()) {
    return fail(service::exit_code_for_open(replayer.status()), replayer.status().message());
  }
  recorder::DdsReplayer& out = **replayer;
  std::set<std::string> replayed_topics;
  std::map<std::uint16_t, std::string> channel_topic;
  for (const recorder::ChannelDecision& d : recorder::plan_channels(info, filter)) {
    if (d.kind == recorder::ChannelDecision::Kind::kFilteredOut) continue;
    if (d.kind == recorder::ChannelDecision::Kind::kRefused) {
      // Topic and reason quote the file: escaped.
      log->error("channel {} ({}): not replayed: {}", d.channel_id,
                 runtime::escape_for_log(d.topic), runtime::escape_for_log(d.reason));
      incomplete = true;
      continue;
    }
    if (auto s = out.add_channel(d.channel_id, d.topic, d.type_name); !s.ok()) {
      log->error("channel {} ({}): not replayed: {}", d.channel_id,
                 runtime::escape_for_log(d.topic), runtime::escape_for_log(s.message()));
      incomplete = true;
      continue;
    }
    replayed_topics.insert(d.topic);
    channel_topic[d.channel_id] = d.topic;
  }
  if (replayed_topics.empty())
    return fail(kExitFailure, "nothing in " + input + " can be replayed");

  const auto missing = out.wait_for_readers(
      std::chrono::milliseconds(static_cast<std::int64_t>(config.wait_for_readers_s * 1000)),
      [&] { return service_app.shutdown().stop_requested(); });
  for (const auto& topic : missing) log->warn("{}: no reader matched; publishing anyway", topic);

  std::ofstream timing;
  if (!timing_report.empty()) {
    timing.open(timing_report, std::ios::trunc);
    if (!timing) return fail(kExitFailure, "cannot write " + timing_report);
    timing << "log_time_ns,scheduled_ns,actual_ns\n";
  }

  mcap::ReadOptions read;
  read.topics = replayed_topics;
  read.start_time_ns = window.start_ns;
  read.end_time_ns = window.end_ns;
  const std::uint64_t span_end = std::min(window.end_ns, info.end_time_ns + 1);
  const double span_s =
      span_end > window.start_ns ? static_cast<double>(span_end - window.start_ns) / 1e9 : 0.0;

  recorder::Pacer pacer(config.rate);
  recorder::TimingStats stats;
  std::uint64_t sent = 0, failed = 0;
  std::map<std::string, std::uint64_t> sent_per_topic;
  bool stopped = false;
  std::int64_t next_progress = runtime::monotonic_ns() + 1'000'000'000;
  log->info("replaying {} topic(s) at {} on domain {}", replayed_topics.size(),
            config.rate > 0.0 ? "rate " + std::to_string(config.rate) : "full speed",
            bus_config.domain_id);
  do {
    pacer.reset();
    std::int64_t pass_start = 0;
    std::uint64_t first_log = 0;
    const core::Status read_status = reader.read_messages(
        read, [&](const mcap::MessageView& m, const mcap::Channel& channel, const mcap::Schema*) {
          const std::int64_t now = runtime::monotonic_ns();
          if (pass_start == 0) {
            pass_start = now;
            first_log = m.log_time_ns;
          }
          const std::int64_t deadline = pacer.deadline_ns(m.log_time_ns, now);
          if (!sleep_until(deadline, service_app.shutdown())) {
            stopped = true;
            return false;
          }
          const std::int64_t actual = runtime::monotonic_ns();
          if (auto s = out.publish(channel.id, m.data, m.size); !s.ok()) {
            if (++failed <= 10) log->error("{}: {}", channel.topic, s.message());
          } else {
            ++sent;
            ++sent_per_topic[channel.topic];
          }
          if (config.rate > 0.0) stats.add(actual - deadline);
          if (timing.is_open()) {
            timing << (m.log_time_ns - first_log) << ',' << (deadline - pass_start) << ','
                   << (actual - pass_start) << '\n';
          }
          if (config.progress && actual >= next_progress) {
            next_progress = actual + 1'000'000'000;
            log->info("{} sent, {:.1f} s / {:.1f} s", sent,
                      static_cast<double>(m.log_time_ns - window.start_ns) / 1e9, span_s);
          }
          return true;
        });
    if (!read_status.ok()) return fail(kExitFailure, read_status.message());
    report_problems();
    if (service_app.shutdown().stop_requested()) stopped = true;
  } while (config.loop && !stopped);

  if (!out.wait_for_acknowledgments(
          std::chrono::milliseconds(static_cast<std::int64_t>(config.ack_timeout_s * 1000)))) {
    log->warn("not every reader acknowledged within {} s", config.ack_timeout_s);
  }
  for (const auto& [topic, count] : sent_per_topic) log->info("{}: {} sent", topic, count);
  log->info("total: {} sent, {} failed{}", sent, failed, stopped ? " (stopped)" : "");
  if (stats.count() > 0) {
    log->info(
        "timing (actual - scheduled) over {} messages: p50 {:.3f} ms, p99 {:.3f} ms, "
        "max {:.3f} ms",
        stats.count(), static_cast<double>(stats.quantile_ns(0.5)) / 1e6,
        static_cast<double>(stats.quantile_ns(0.99)) / 1e6,
        static_cast<double>(stats.max_ns()) / 1e6);
  }
  if (timing.is_open()) {
    timing.flush();
    if (!timing) return fail(kExitFailure, "writing " + timing_report + " failed");
  }
  if (failed > 0) incomplete = true;
  if (incomplete) {
    return fail(kExitIncomplete, "replayed what could be read; see the errors above");
  }
  return service::kExitOk;
}
