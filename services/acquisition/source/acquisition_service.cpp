#include "mwd/acquisition/acquisition_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <spdlog/sinks/null_sink.h>

namespace mwd::acquisition {
namespace {

// How long one sleep may last, so a stop request is seen promptly at slow rates.
constexpr std::int64_t kMaxSleepSliceNs = 100'000'000;

// Log the 1st, 10th, 100th, ... and then every 1000th occurrence of a repeated problem.
bool worth_logging(std::uint64_t count) {
  if (count >= 1000) return count % 1000 == 0;
  for (std::uint64_t n = 1; n <= count; n *= 10) {
    if (n == count) return true;
  }
  return false;
}

}  // namespace

AcquisitionService::AcquisitionService(AcquisitionConfig config, transport::MessageBus& bus,
                                       std::vector<std::unique_ptr<SampleSource>> sources,
                                       PacingClock& clock, std::shared_ptr<spdlog::logger> logger)
    : config_(std::move(config)),
      bus_(bus),
      sources_(std::move(sources)),
      tools_(sources_.size()),
      clock_(clock),
      logger_(logger ? std::move(logger)
                     : std::make_shared<spdlog::logger>(
                           "mwd-acquisition", std::make_shared<spdlog::sinks::null_sink_mt>())) {}

bool AcquisitionService::done() const {
  for (const auto& tool : tools_) {
    const bool finished =
        tool.ended || (config_.max_samples > 0 && tool.next_sequence >= config_.max_samples);
    if (!finished) return false;
  }
  return true;
}

void AcquisitionService::tick(std::int64_t tick_wall_ns) {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    ToolState& tool = tools_[i];
    if (tool.ended) continue;
    if (config_.max_samples > 0 && tool.next_sequence >= config_.max_samples) continue;
    SampleSource& source = *sources_[i];
    auto read = source.read(tool.next_sequence, tick_wall_ns);
    if (!read.ok()) {
      ++counters_.read_failures;
      if (worth_logging(counters_.read_failures)) {
        logger_->warn("tool {}: read of sample {} failed ({} failures so far): {}",
                      source.tool_id(), tool.next_sequence, counters_.read_failures,
                      read.status().message());
      }
      continue;
    }
    if (!read.value()) {
      tool.ended = true;
      logger_->info("tool {}: source ended after {} samples", source.tool_id(), tool.next_sequence);
      continue;
    }
    transport::RawSampleMsg& msg = *read.value();
    msg.tool_id = source.tool_id();
    msg.sequence = tool.next_sequence++;
    ++counters_.samples_read;
    if (msg.inclinometer_status != 0 || msg.magnetometer_status != 0) ++counters_.flagged;
    if (core::Status written = sample_writer_->write(msg); !written.ok()) {
      ++counters_.publish_failures;
      if (worth_logging(counters_.publish_failures)) {
        logger_->warn("tool {}: sample {} not published ({} so far): {}", msg.tool_id, msg.sequence,
                      counters_.publish_failures, written.message());
      }
      continue;
    }
    ++counters_.published;
    if (observer_) observer_(i, msg);
  }
}

void AcquisitionService::publish_health() {
  transport::ServiceHealthMsg health;
  health.service = config_.service_name;
  health.t_report_ns = clock_.wall_ns();
  health.samples_received = counters_.samples_read;
  health.samples_rejected = counters_.read_failures + counters_.publish_failures;
  health.solutions_published = counters_.published;
  health.detail = "ticks=" + std::to_string(counters_.ticks) +
                  " skipped_ticks=" + std::to_string(counters_.skipped_ticks) +
                  " read_failures=" + std::to_string(counters_.read_failures) +
                  " publish_failures=" + std::to_string(counters_.publish_failures) +
                  " flagged=" + std::to_string(counters_.flagged);
  for (const auto& source : sources_) {
    const std::string detail = source->detail();
    if (!detail.empty()) health.detail += "; " + source->tool_id() + ": " + detail;
  }
  ++counters_.health_reports;
  if (core::Status written = health_writer_->write(health); !written.ok()) {
    logger_->warn("health report not published: {}", written.message());
  }
}

core::Status AcquisitionService::run(const std::function<bool()>& stop_requested) {
  if (!(config_.rate_hz > 0.0) || !std::isfinite(config_.rate_hz)) {
    return {core::StatusCode::kInvalidArgument, "acquisition rate must be a positive number of Hz"};
  }
  if (sources_.empty()) return {core::StatusCode::kInvalidArgument, "no sample sources"};
  auto sample_writer = bus_.writer<transport::RawSampleMsg>();
  if (!sample_writer.ok()) return sample_writer.status();
  sample_writer_ = std::move(sample_writer).value();
  auto health_writer = bus_.writer<transport::ServiceHealthMsg>();
  if (!health_writer.ok()) return health_writer.status();
  health_writer_ = std::move(health_writer).value();

  if (config_.wait_for_readers_s > 0.0) {
    const std::int64_t give_up_ns =
        clock_.now_ns() + static_cast<std::int64_t>(std::llround(config_.wait_for_readers_s * 1e9));
    const int wanted = std::max(config_.min_readers, 1);
    while (sample_writer_->matched_readers() < wanted && clock_.now_ns() < give_up_ns &&
           !(stop_requested && stop_requested())) {
      clock_.sleep_until_ns(clock_.now_ns() + 10'000'000);
    }
    if (const int matched = sample_writer_->matched_readers(); matched < wanted) {
      logger_->warn("{} of {} reader(s) of the raw samples after {} s: publishing anyway", matched,
                    wanted, config_.wait_for_readers_s);
    }
  }

  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
  const auto health_ns =
      static_cast<std::int64_t>(std::llround(std::max(config_.health_interval_s, 0.001) * 1e9));
  const std::int64_t start_ns = clock_.now_ns();
  const std::int64_t start_wall_ns = clock_.wall_ns();
  const Pacer pacer(start_ns, period_ns);
  std::int64_t next_health_ns = start_ns + health_ns;
  logger_->info("acquiring {} tool(s) at {} Hz", sources_.size(), config_.rate_hz);

  Pacer::Tick tick = pacer.first();
  const auto stop = [&] { return stop_requested && stop_requested(); };
  while (!stop()) {
    bool stopped = false;
    for (std::int64_t now = clock_.now_ns(); now < tick.deadline_ns; now = clock_.now_ns()) {
      if (stop()) {
        stopped = true;
        break;
      }
      clock_.sleep_until_ns(std::min(tick.deadline_ns, now + kMaxSleepSliceNs));
    }
    if (stopped) break;
    this->tick(start_wall_ns + (tick.deadline_ns - start_ns));
    ++counters_.ticks;
    if (done()) break;
    const std::int64_t now = clock_.now_ns();
    if (now >= next_health_ns) {
      publish_health();
      while (next_health_ns <= now) next_health_ns += health_ns;
    }
    tick = pacer.next(tick, now);
    if (tick.skipped > 0) {
      counters_.skipped_ticks += tick.skipped;
      logger_->warn("fell behind by {} tick(s) of {} ms: skipped ({} skipped so far)", tick.skipped,
                    period_ns / 1e6, counters_.skipped_ticks);
    }
  }
  publish_health();
  // The last samples may still be in flight: an exiting writer would take them with it.
  if (!sample_writer_->wait_for_acknowledgments(std::chrono::seconds(5))) {
    logger_->warn("the last samples were not acknowledged by every reader within 5 s");
  }
  logger_->info("stopped: {} samples published, {} ticks skipped, {} read failures",
                counters_.published, counters_.skipped_ticks, counters_.read_failures);
  return {};
}

}  // namespace mwd::acquisition
