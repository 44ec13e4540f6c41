#include "mwd/gateway/gateway_service.hpp"

#include <algorithm>
#include <utility>

#include "mwd/core/qc_flags.hpp"
#include "mwd/gateway/line_pacer.hpp"
#include "mwd/runtime/peer_text.hpp"

namespace mwd::gateway {
namespace {

constexpr std::uint32_t kQcGeometryMask = core::kQcAzimuthUndefined |
                                          core::kQcGravityToolfaceUndefined |
                                          core::kQcMagneticToolfaceUndefined;
// Tool ids remembered for "first attitude of tool X" log lines; beyond this, no more lines.
constexpr std::size_t kMaxToolsRemembered = 256;
constexpr std::uint64_t kInvalidToolIdsLogged = 10;

std::chrono::nanoseconds steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::steady_clock::now().time_since_epoch());
}

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

GatewayService::GatewayService(transport::MessageBus& bus, log_store::LogWriter& log_writer,
                               GatewayConfig config, std::shared_ptr<spdlog::logger> logger)
    : bus_(bus),
      log_writer_(log_writer),
      config_(std::move(config)),
      policy_{config_.header, config_.reject_suspect},
      interval_(gateway::frame_interval(config_.line, config_.min_interval)),
      logger_(std::move(logger)) {}

GatewayService::~GatewayService() {
  stop();
}

core::Status GatewayService::start() {
  if (started_) return {core::StatusCode::kInvalidArgument, "gateway already started"};
  if (config_.tool_id.empty()) {
    return {
        core::StatusCode::kInvalidArgument,
        "no serial tool id configured (serial.tool_id or --tool-id): the line carries one tool"};
  }
  if (core::Status valid = runtime::check_tool_id(config_.tool_id); !valid.ok()) {
    return {core::StatusCode::kInvalidArgument, "serial.tool_id: " + valid.message()};
  }
  if (!core::is_valid_legacy_header(config_.header)) {
    return {core::StatusCode::kInvalidArgument,
            "header " + serial::header_byte_text(config_.header) +
                " is a valid BCD byte; a legacy header needs a nibble above 9"};
  }
  core::Result<serial::SerialPort> port = serial::SerialPort::open(config_.line);
  if (!port.ok()) return port.status();
  port_.emplace(std::move(port).value());

  auto health = bus_.writer<transport::ServiceHealthMsg>();
  if (!health.ok()) return health.status();
  health_writer_ = std::move(health).value();

  started_ = true;
  writer_ = std::thread([this] { run_writer(); });
  if (config_.catch_up) {
    // Only to the log store: the line and WITS carry the live attitudes, not history.
    HistoryCatchUp::Options options;
    options.hold = config_.catch_up_hold;
    catch_up_ = std::make_unique<HistoryCatchUp>(
        bus_,
        [this](const transport::AttitudeMsg& attitude, const transport::ReceiveInfo&) {
          if (!runtime::check_tool_id(attitude.tool_id).ok()) return;
          ++history_attitudes_;
          log_writer_.enqueue(attitude);
        },
        options, logger_);
  }
  auto subscription = bus_.subscribe<transport::AttitudeMsg>(
      [this](const transport::AttitudeMsg& attitude, const transport::ReceiveInfo& info) {
        on_attitude(attitude, info);
      });
  if (!subscription.ok()) {
    stop();
    return subscription.status();
  }
  subscription_ = std::move(subscription).value();
  // Survey stations of every tool go to the log store (and the line tool's to WITS).
  auto stations = bus_.subscribe<transport::SurveyStationMsg>(
      [this](const transport::SurveyStationMsg& station, const transport::ReceiveInfo&) {
        ++stations_received_;
        if (refuse_tool_id(station.tool_id, "a survey station")) return;
        log_writer_.enqueue(station);
        if (wits_ != nullptr) wits_->on_survey_station(station);
      });
  if (!stations.ok()) {
    stop();
    return stations.status();
  }
  station_subscription_ = std::move(stations).value();
  logger_->info("serial line {} {} {}, tool {}, header {}, one frame per {:.3f} ms",
                config_.line.device, config_.line.baud, serial::framing_name(config_.line),
                config_.tool_id, serial::header_byte_text(config_.header),
                std::chrono::duration<double, std::milli>(interval_).count());
  return {};
}

void GatewayService::stop() {
  // The subscription's destructor waits for a running callback: after it, nothing puts.
  subscription_.reset();
  station_subscription_.reset();
  if (catch_up_) {
    // Its counters outlive it, for the health published after stop().
    owner_changes_at_stop_ = catch_up_->owner_changes();
    live_gaps_at_stop_ = catch_up_->live_gaps();
    catch_ups_at_stop_ = catch_up_->catch_ups();
    catch_up_.reset();
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stop_ && !writer_.joinable()) return;
    stop_ = true;
    if (mailbox_.take()) ++frames_superseded_;
  }
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
  port_.reset();
}

void GatewayService::on_attitude(const transport::AttitudeMsg& attitude,
                                 const transport::ReceiveInfo& info) {
  ++attitudes_received_;
  if (refuse_tool_id(attitude.tool_id, "an attitude")) return;
  log_writer_.enqueue(attitude);
  if (catch_up_) {
    catch_up_->observe(attitude.tool_id, info.writer, attitude.sequence, info.source_timestamp_ns);
  }
  if (attitude.qc & ~kQcGeometryMask) ++qc_flagged_;

  if (attitude.tool_id != config_.tool_id) {
    ++other_tools_;
    if (other_tools_seen_.size() < kMaxToolsRemembered &&
        other_tools_seen_.insert(attitude.tool_id).second) {
      logger_->info("attitudes of tool '{}' are logged, not framed: the line carries tool '{}'",
                    attitude.tool_id, config_.tool_id);
    }
    return;
  }

  const FrameDecision decision = decide_frame(attitude, policy_);
  if (!decision.frame) {
    ++rejected_;
    if (!in_reject_run_) {
      logger_->warn(
          "not framing attitude {} of tool {}: {} (further rejections at debug level until one "
          "is framed)",
          attitude.sequence, attitude.tool_id, decision.reason);
      in_reject_run_ = true;
    } else {
      logger_->debug("not framing attitude {}: {}", attitude.sequence, decision.reason);
    }
    return;
  }
  if (in_reject_run_) {
    logger_->info("framing again from attitude {}", attitude.sequence);
    in_reject_run_ = false;
  }
  if (too_old_to_frame(info, config_.max_age)) {
    ++stale_;
    if (!in_stale_run_) {
      logger_->info(
          "attitude {} of tool {} is {:.1f} s old on arrival (history): logged, not framed",
          attitude.sequence, attitude.tool_id,
          static_cast<double>(info.reception_timestamp_ns - info.source_timestamp_ns) * 1e-9);
      in_stale_run_ = true;
    }
    return;
  }
  in_stale_run_ = false;
  if (decision.suspect) ++frames_suspect_;
  if (wits_ != nullptr) wits_->on_attitude(attitude);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return;
    if (mailbox_.put(*decision.frame)) ++frames_superseded_;
  }
  wake_.notify_one();
}

void GatewayService::run_writer() {
  LinePacer pacer(interval_);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (!port_) {
      if (!reopen_port(lock)) break;
      continue;
    }
    wake_.wait(lock, [this] { return stop_ || mailbox_.has_value(); });
    if (stop_) break;
    const std::chrono::nanoseconds now = steady_now();
    const std::chrono::nanoseconds wait = pacer.wait_at(now);
    if (wait.count() > 0) {
      // Newer attitudes may replace the one waiting meanwhile: the newest goes out.
      wake_.wait_for(lock, wait, [this] { return stop_; });
      continue;
    }
    const std::optional<core::LegacyFrameBytes> frame = mailbox_.take();
    lock.unlock();
    pacer.sent_at(now);
    write_frame(*frame);
    lock.lock();
  }
}

bool GatewayService::reopen_port(std::unique_lock<std::mutex>& lock) {
  std::chrono::milliseconds backoff = config_.reopen_backoff_initial;
  std::uint64_t attempts = 0;
  while (!stop_) {
    // Wait first: the device just failed, and a USB adapter takes a moment to come back.
    wake_.wait_for(lock, backoff, [this] { return stop_; });
    if (stop_) break;
    lock.unlock();
    core::Result<serial::SerialPort> port = serial::SerialPort::open(config_.line);
    lock.lock();
    ++attempts;
    if (port.ok()) {
      port_.emplace(std::move(port).value());
      ++port_reopens_;
      logger_->info("serial device {} reopened after {} attempt(s)", config_.line.device, attempts);
      return true;
    }
    if (attempts == 1) {
      logger_->error("cannot reopen serial device: {} (retrying, backoff up to {} ms)",
                     port.status().message(), config_.reopen_backoff_max.count());
    } else {
      logger_->debug("reopen attempt {} failed: {}", attempts, port.status().message());
    }
    backoff = std::min(backoff * 2, config_.reopen_backoff_max);
  }
  return false;
}

void GatewayService::write_frame(const core::LegacyFrameBytes& frame) {
  const core::Result<std::size_t> written =
      port_->write(frame.data(), frame.size(), config_.write_timeout);
  if (!written.ok()) {
    ++write_errors_;
    logger_->error("{}; closing the port and reopening", written.status().message());
    port_.reset();
    in_error_run_ = false;
    return;
  }
  if (*written < frame.size()) {
    ++write_errors_;
    // What still waits in the driver is stale by now (and may end in half a frame): drop it,
    // so that the line resumes with the newest frame rather than a backlog.
    const core::Status discarded = port_->discard_output();
    if (!discarded.ok()) logger_->warn("{}", discarded.message());
    if (!in_error_run_) {
      logger_->warn(
          "serial write to {} timed out after {} of {} bytes ({} ms): the line does not drain "
          "(further timeouts at debug level)",
          config_.line.device, *written, frame.size(), config_.write_timeout.count());
      in_error_run_ = true;
    } else {
      logger_->debug("serial write timed out after {} of {} bytes", *written, frame.size());
    }
    return;
  }
  ++frames_written_;
  if (in_error_run_) {
    logger_->info("serial line {} takes frames again", config_.line.device);
    in_error_run_ = false;
  }
}

bool GatewayService::refuse_tool_id(const std::string& tool_id, const char* what) {
  const core::Status valid = runtime::check_tool_id(tool_id);
  if (valid.ok()) return false;
  // Counted always, logged for the first few: a hostile peer must not flood the log either.
  if (++invalid_tool_ids_ <= kInvalidToolIdsLogged) {
    logger_->warn("{} refused, not logged: {}", what, valid.message());
  }
  return true;
}

GatewayStats GatewayService::stats() const {
  GatewayStats stats;
  stats.attitudes_received = attitudes_received_.load();
  stats.frames_written = frames_written_.load();
  stats.frames_superseded = frames_superseded_.load();
  stats.frames_suspect = frames_suspect_.load();
  stats.write_errors = write_errors_.load();
  stats.port_reopens = port_reopens_.load();
  stats.rejected = rejected_.load();
  stats.stale = stale_.load();
  stats.other_tools = other_tools_.load();
  stats.qc_flagged = qc_flagged_.load();
  stats.survey_stations = stations_received_.load();
  stats.invalid_tool_ids = invalid_tool_ids_.load();
  stats.owner_changes = owner_changes_at_stop_.load();
  stats.catch_ups = catch_ups_at_stop_.load();
  stats.live_gaps = live_gaps_at_stop_.load();
  if (catch_up_) {
    stats.owner_changes = catch_up_->owner_changes();
    stats.live_gaps = catch_up_->live_gaps();
    stats.catch_ups = catch_up_->catch_ups();
  }
  stats.history_attitudes = history_attitudes_.load();
  return stats;
}

std::string GatewayService::stats_text() const {
  const GatewayStats s = stats();
  const log_store::LogWriterStats log = log_writer_.stats();
  // What the full backlog shed: the store shows it as gaps once it writes rows after them.
  const std::string shed =
      messages::SequenceGaps::describe_tracks(log_writer_.shed_ranges(), kGapRangesReported);
  return "attitudes_received=" + std::to_string(s.attitudes_received) +
         " frames_written=" + std::to_string(s.frames_written) +
         " frames_superseded=" + std::to_string(s.frames_superseded) +
         " frames_suspect=" + std::to_string(s.frames_suspect) +
         " write_errors=" + std::to_string(s.write_errors) +
         " port_reopens=" + std::to_string(s.port_reopens) +
         " rejected=" + std::to_string(s.rejected) + " stale=" + std::to_string(s.stale) +
         " other_tools=" + std::to_string(s.other_tools) +
         " qc_flagged=" + std::to_string(s.qc_flagged) +
         " survey_stations=" + std::to_string(s.survey_stations) +
         " invalid_tool_ids=" + std::to_string(s.invalid_tool_ids) +
         " owner_changes=" + std::to_string(s.owner_changes) +
         " live_gaps=" + std::to_string(s.live_gaps) + " catch_ups=" + std::to_string(s.catch_ups) +
         " history_attitudes=" + std::to_string(s.history_attitudes) +
         " log_enqueued=" + std::to_string(log.enqueued) +
         " log_written=" + std::to_string(log.written) +
         " log_write_errors=" + std::to_string(log.write_errors) +
         " log_pending=" + std::to_string(log.pending) + " log_shed=" + std::to_string(log.shed) +
         " log_shed_ranges=" + (shed.empty() ? "none" : shed) +
         " log_shed_ranges_forgotten=" + std::to_string(log.shed_ranges_forgotten);
}

std::string GatewayService::gaps_text() const {
  const auto gaps = log_writer_.sequence_gaps();
  std::uint64_t ranges = 0, missing = 0;
  for (const auto& [tool, track] : gaps) {
    ranges += track.gaps.size();
    for (const messages::SequenceGap& gap : track.gaps) missing += gap.size();
  }
  const std::string listed = messages::SequenceGaps::describe_tracks(gaps, kGapRangesReported);
  return "gaps=" + std::to_string(ranges) + " missing=" + std::to_string(missing) +
         " gap_ranges=" + (listed.empty() ? "none" : listed);
}

transport::ServiceHealthMsg GatewayService::health_message() const {
  const GatewayStats s = stats();
  transport::ServiceHealthMsg health;
  health.service = config_.service_name;
  health.t_report_ns = wall_clock_ns();
  health.samples_received = s.attitudes_received;
  health.samples_rejected = s.rejected;
  health.solutions_published = s.frames_written;
  health.qc_flagged = s.qc_flagged;
  health.unknown_tools = s.other_tools;
  health.detail = stats_text() + " " + gaps_text() + " line=" + config_.line.device +
                  " tool=" + config_.tool_id;
  return health;
}

core::Status GatewayService::publish_health() {
  if (!health_writer_) return {core::StatusCode::kIoError, "gateway not started"};
  return health_writer_->write(health_message());
}

}  // namespace mwd::gateway
