// mwd-record: records rig topics from the DDS bus to MCAP files (schema omgidl + IDL text,
// message encoding cdr, the payload as received), flushing a chunk at least every second so
// that a recorder killed without warning leaves its complete chunks readable.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "mwd/mcap/mcap_types.hpp"
#include "mwd/recorder/dds_recorder.hpp"
#include "mwd/recorder/record_queue.hpp"
#include "mwd/recorder/record_writer.hpp"
#include "mwd/recorder/recorder_config.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"
#include "mwd/transport/fastdds_topics.hpp"

namespace {

constexpr const char* kDescription = R"(Records rig topics to an MCAP file (eProsima DDS Record &
Replay's layout: schema = DDS type name with the IDL text, channel = DDS topic with its QoS,
messages = CDR payloads as received, log time = reception, publish time = source timestamp).
Chunks reach the disk at least every flush interval; SIGINT/SIGTERM close the file with its
summary. Flags override the config file.)";

const std::vector<mwd::service::ExitCodeNote> kNotes{
    {mwd::service::kExitFailure, "the file failed or a received sample was not written"}};

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  using service::kExitFailure;
  using service::kExitUsage;
  // First, before any thread starts.
  service::ServiceApp service_app{"mwd-record", kDescription, kNotes};
  service::BusOptions bus_options{service_app};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](int code, const std::string& message) {
    return service_app.fail(code, message);
  };
  std::optional<std::string> output, compression;
  std::vector<std::string> topics;
  std::optional<std::uint64_t> chunk_size;
  std::optional<double> split_size_mb, split_duration_s, duration_s, flush_interval_s;
  app.add_option("--output,-o", output, "output file (default rig-<UTC timestamp>.mcap)");
  app.add_option("--topic", topics, "record this topic (repeatable; default every rig topic)");
  app.add_option("--compression", compression, "zstd | lz4 | none (default zstd)")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  app.add_option("--chunk-size", chunk_size, "uncompressed bytes per chunk (default 1 MiB)")
      ->check(CLI::PositiveNumber);
  app.add_option("--split-size-mb", split_size_mb, "start a new file at this size (name-000...)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--split-duration-s", split_duration_s,
                 "start a new file after this much log time (name-000...)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration-s", duration_s, "stop after this long (default: until a signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--flush-interval-s", flush_interval_s,
                 "a chunk reaches the disk at least this often (default 1)")
      ->check(CLI::PositiveNumber);
  if (auto code = service_app.parse(argc, argv)) return *code;

  // The config file first, then the flags over it.
  recorder::RecordConfig config;
  transport::FastDdsBusConfig& bus_config = bus_options.config();
  if (auto s = service_app.load_config([&](const YAML::Node& root) {
        return recorder::read_record_config(root, config, service_app.config_path());
      });
      !s.ok()) {
    return fail(kExitUsage, s.message());
  }
  if (output) config.output = *output;
  if (!topics.empty()) config.topics = topics;
  if (compression) config.compression = *compression;
  if (chunk_size) config.chunk_size = *chunk_size;
  if (split_size_mb) config.split_size_mb = *split_size_mb;
  if (split_duration_s) config.split_duration_s = *split_duration_s;
  if (duration_s) config.duration_s = *duration_s;
  if (flush_interval_s) config.flush_interval_s = *flush_interval_s;
  if (auto s = recorder::validate_record_config(config); !s.ok()) {
    return fail(kExitUsage, s.message());
  }
  if (config.topics.empty()) {
    for (const auto& t : transport::fastdds_topics()) config.topics.push_back(t.topic);
  }
  if (config.output.empty())
    config.output = recorder::default_output_name(runtime::wall_clock_ns());

  auto logger = service_app.make_logger(config.log_level);
  if (!logger.ok()) return fail(kExitUsage, logger.status().message());
  auto log = logger.value();

  auto dds = recorder::DdsRecorder::create(bus_config, config.topics);
  if (!dds.ok()) return fail(service::exit_code_for_open(dds.status()), dds.status().message());
  recorder::DdsRecorder& rec = **dds;

  recorder::RecordWriterOptions options;
  options.path = config.output;
  options.compression = *mcap::parse_compression(config.compression);
  options.chunk_size = config.chunk_size;
  options.split_size_bytes = static_cast<std::uint64_t>(std::llround(config.split_size_mb * 1e6));
  options.split_duration_ns =
      static_cast<std::int64_t>(std::llround(config.split_duration_s * 1e9));
  options.flush_interval_ns =
      static_cast<std::int64_t>(std::llround(config.flush_interval_s * 1e9));
  options.library = service_app.name() + " " + MWD_VERSION;
  auto writer = recorder::RecordWriter::open(options, rec.topics(), runtime::monotonic_ns());
  if (!writer.ok()) return fail(kExitFailure, writer.status().message());
  recorder::RecordQueue queue(std::move(writer).value(), log);

  if (auto s = rec.start(queue); !s.ok()) return fail(service::kExitUnavailable, s.message());
  log->info("recording {} topic(s) on domain {} to {}", config.topics.size(), bus_config.domain_id,
            config.output);

  const auto started = std::chrono::steady_clock::now();
  const auto limit = std::chrono::nanoseconds(static_cast<std::int64_t>(config.duration_s * 1e9));
  while (!service_app.shutdown().wait_for(std::chrono::milliseconds(100))) {
    if (config.duration_s > 0.0 && std::chrono::steady_clock::now() - started >= limit) break;
    // A failed write (a full disk) fails every later one: stop, closing what the file holds, and
    // exit 1, rather than run on recording nothing.
    if (queue.failed()) {
      log->error("the recording failed: stopping");
      break;
    }
  }
  if (service_app.shutdown().signal_number() != 0)
    log->info("signal {}: stopping", service_app.shutdown().signal_number());

  // No more samples, then everything queued to disk, then the summary.
  rec.stop();
  const core::Status finished = queue.finish();

  std::uint64_t received = 0, lost = 0, rejected = 0;
  for (std::size_t i = 0; i < config.topics.size(); ++i) {
    const recorder::TopicCounts c = rec.counts(i);
    received += c.received;
    lost += c.lost;
    rejected += c.rejected;
    log->info("{}: received {}, written {}, lost {}, rejected {}", config.topics[i], c.received,
              queue.writer().written(i), c.lost, c.rejected);
  }
  const std::uint64_t written = queue.writer().written_total() - queue.writer().unwritten();
  const std::uint64_t dropped = queue.dropped();
  log->info("total: received {}, written {}, dropped {}, lost {}, rejected {}, queue high water {}",
            received, written, dropped, lost, rejected, queue.high_water());
  for (const std::string& file : queue.writer().files()) log->info("file: {}", file);
  const std::string not_written =
      std::to_string(received - std::min(received, written)) + " received sample(s) not written";
  if (!finished.ok()) return fail(kExitFailure, finished.message() + "; " + not_written);
  if (dropped > 0 || written != received) return fail(kExitFailure, not_written);
  return service::kExitOk;
}
