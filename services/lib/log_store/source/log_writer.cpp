#include "mwd/log_store/log_writer.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

#include <spdlog/spdlog.h>

namespace mwd::log_store {

namespace {

LogWriterConfig checked(LogWriterConfig config) {
  config.batch_size = std::max<std::size_t>(config.batch_size, 1);
  // The batch being retried is never shed: the cap must leave room for it.
  config.max_backlog = std::max(config.max_backlog, config.batch_size);
  return config;
}

}  // namespace

LogWriter::LogWriter(StoreOpener open, std::string path, LogWriterConfig config,
                     std::shared_ptr<spdlog::logger> logger)
    : opener_(std::move(open)),
      path_(std::move(path)),
      config_(checked(std::move(config))),
      logger_(logger ? std::move(logger) : spdlog::default_logger()),
      thread_([this] { run(); }) {}

LogWriter::LogWriter(std::unique_ptr<LogStore> store, LogWriterConfig config,
                     std::shared_ptr<spdlog::logger> logger)
    : store_(std::move(store)),
      path_(store_->path()),
      config_(checked(std::move(config))),
      logger_(logger ? std::move(logger) : spdlog::default_logger()),
      thread_([this] { run(); }) {
  take_initial_gaps();
}

void LogWriter::take_initial_gaps() {
  // The gaps the store already had (the thread only looks at them after a write).
  std::map<std::string, messages::SequenceTrack> gaps;
  for (const auto& [tool, track] : store_->gap_tracker().tracks()) {
    if (!track.gaps.empty()) gaps.emplace(tool, track);
  }
  if (!gaps.empty()) {
    logger_->warn("log store {}: sequences missing: {}", path_,
                  messages::SequenceGaps::describe_tracks(gaps, 20));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  gaps_ = std::move(gaps);
}

core::Status LogWriter::open_store() {
  auto opened = opener_();
  if (!opened.ok()) return opened.status();
  store_ = std::move(opened).value();
  gap_revision_ = store_->gap_revision();
  logger_->info("log store {}: opened", path_);
  take_initial_gaps();
  return {};
}

LogWriter::~LogWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_one();
  thread_.join();
}

void LogWriter::enqueue(const messages::AttitudeMsg& attitude) {
  bool wake = false;
  bool shed = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(attitude);
    ++enqueued_;
    // max_backlog >= batch_size >= in_flight_, so the queue holds one to shed.
    if (queue_.size() + in_flight_ > config_.max_backlog) {
      shed_oldest();
      shed = true;
    }
    // The writer waits either for a first row or for a full batch: wake it for those only.
    wake = queue_.size() == 1 || queue_.size() >= config_.batch_size;
  }
  if (wake) work_cv_.notify_one();
  if (shed) written_cv_.notify_all();  // a flush() counts shed attitudes as done
}

void LogWriter::shed_oldest() {
  messages::AttitudeMsg& oldest = queue_.front();
  messages::SequenceTrack& track = shed_ranges_[oldest.tool_id];
  // The queue is in arrival order, so a tool's shed sequences mostly run on: one range each.
  if (!track.gaps.empty() && track.gaps.back().last + 1 == oldest.sequence) {
    track.gaps.back().last = oldest.sequence;
    track.gaps.back().t_after_ns = oldest.t_sample_ns;
  } else {
    track.gaps.push_back(
        {oldest.sequence, oldest.sequence, oldest.t_sample_ns, oldest.t_sample_ns, 0});
    // Ranges split when batches are written between sheds (a slow disk at the cap): the newest
    // are kept, so a backlog full for days holds kilobytes, not one range per batch.
    if (track.gaps.size() > kShedRangesKept) {
      track.gaps.erase(track.gaps.begin());
      ++shed_ranges_forgotten_;
    }
  }
  track.last_sequence = oldest.sequence;
  track.last_t_sample_ns = oldest.t_sample_ns;
  queue_.pop_front();
  ++shed_;
}

std::map<std::string, messages::SequenceTrack> LogWriter::shed_ranges() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return shed_ranges_;
}

void LogWriter::enqueue(const messages::SurveyStationMsg& station) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stations_.push_back(station);
    ++enqueued_;
  }
  work_cv_.notify_one();  // stations are rare and wanted at once
}

std::map<std::string, messages::SequenceTrack> LogWriter::sequence_gaps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return gaps_;
}

namespace {

std::string range_text(const std::string& tool, const messages::SequenceGap& gap) {
  return "tool " + tool + " sequences " + std::to_string(gap.first) + "-" +
         std::to_string(gap.last) + " (" + std::to_string(gap.size()) + ")";
}

bool holds(const std::map<std::string, messages::SequenceTrack>& tracks, const std::string& tool,
           const messages::SequenceGap& gap) {
  const auto found = tracks.find(tool);
  if (found == tracks.end()) return false;
  for (const messages::SequenceGap& g : found->second.gaps) {
    if (g.first == gap.first && g.last == gap.last) return true;
  }
  return false;
}

}  // namespace

void LogWriter::take_gaps() {
  std::map<std::string, messages::SequenceTrack> now;
  for (const auto& [tool, track] : store_->gap_tracker().tracks()) {
    if (!track.gaps.empty()) now.emplace(tool, track);
  }
  std::map<std::string, messages::SequenceTrack> was;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    was = gaps_;
  }
  for (const auto& [tool, track] : now) {
    for (const messages::SequenceGap& gap : track.gaps) {
      if (!holds(was, tool, gap)) {
        logger_->warn("log store {}: {} missing", path_, range_text(tool, gap));
      }
    }
  }
  for (const auto& [tool, track] : was) {
    for (const messages::SequenceGap& gap : track.gaps) {
      if (!holds(now, tool, gap)) {
        logger_->info("log store {}: {} no longer missing as such (filled, wholly or in part)",
                      path_, range_text(tool, gap));
      }
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  gaps_ = std::move(now);
}

LogWriterStats LogWriter::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {enqueued_,
          written_,
          write_errors_,
          shed_,
          enqueued_ - written_ - shed_,
          shed_ranges_forgotten_};
}

void LogWriter::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = enqueued_;
  flush_target_ = std::max(flush_target_, target);
  work_cv_.notify_one();
  written_cv_.wait(lock, [&] { return written_ + shed_ >= target; });
}

bool LogWriter::flush_for(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = enqueued_;
  flush_target_ = std::max(flush_target_, target);
  work_cv_.notify_one();
  return written_cv_.wait_for(lock, timeout, [&] { return written_ + shed_ >= target; });
}

void LogWriter::take_batch(std::unique_lock<std::mutex>& lock, Batch& batch) {
  // A batch is full, or as full as flush_interval after its first row made it, or whatever
  // is there when someone waits for it (flush, shutdown), or a station came.
  work_cv_.wait_for(lock, config_.flush_interval, [this] {
    return stop_ || queue_.size() >= config_.batch_size || flush_target_ > written_ + shed_ ||
           !stations_.empty();
  });
  const std::size_t n = std::min(config_.batch_size, queue_.size());
  batch.attitudes.assign(std::make_move_iterator(queue_.begin()),
                         std::make_move_iterator(queue_.begin() + static_cast<std::ptrdiff_t>(n)));
  queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
  in_flight_ = n;
  while (!stations_.empty()) {
    batch.stations.push_back(std::move(stations_.front()));
    stations_.pop_front();
  }
}

core::Status LogWriter::write(Batch& batch, std::unique_lock<std::mutex>& lock) {
  if (!store_) {
    lock.unlock();
    core::Status opened = open_store();
    lock.lock();
    if (!opened.ok()) return opened;
  }
  if (!batch.attitudes.empty()) {
    lock.unlock();
    core::Status status = store_->append(batch.attitudes);
    if (status.ok() && store_->gap_revision() != gap_revision_) {
      gap_revision_ = store_->gap_revision();
      take_gaps();
    }
    lock.lock();
    if (!status.ok()) return status;
    written_ += batch.attitudes.size();
    in_flight_ = 0;
    batch.attitudes.clear();
    written_cv_.notify_all();
  }
  while (!batch.stations.empty()) {
    lock.unlock();
    core::Status status = store_->append_survey_station(batch.stations.front());
    lock.lock();
    if (!status.ok()) return status;
    batch.stations.pop_front();
    ++written_;
    written_cv_.notify_all();
  }
  return {};
}

void LogWriter::run() {
  Batch batch;
  std::uint64_t consecutive_failures = 0;
  std::chrono::milliseconds backoff = config_.retry_backoff;
  std::chrono::steady_clock::time_point give_up_at{};
  bool stopping = false;

  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (batch.empty()) {
      work_cv_.wait(lock, [this] { return stop_ || !queue_.empty() || !stations_.empty(); });
      if (queue_.empty() && stations_.empty()) return;  // stopped and everything written
      take_batch(lock, batch);
    }
    const core::Status status = write(batch, lock);
    const bool shed_unreported = shed_ != shed_reported_;

    if (status.ok()) {
      if (consecutive_failures > 0) {
        lock.unlock();
        logger_->info("log store {}: writing again after {} failed attempts", path_,
                      consecutive_failures);
        // Everything shed in the run, now that the store will show it as gaps.
        report_shed(true);
        lock.lock();
        consecutive_failures = 0;
        errors_since_log_ = 0;
        last_error_log_ = {};
        backoff = config_.retry_backoff;
      } else if (shed_unreported) {
        lock.unlock();
        report_shed(false);  // a store slower than the bus, though not failing
        lock.lock();
      }
      continue;
    }

    ++write_errors_;
    ++consecutive_failures;
    const std::uint64_t pending = enqueued_ - written_ - shed_;
    if (stop_ && !stopping) {
      stopping = true;
      give_up_at = std::chrono::steady_clock::now() + config_.shutdown_retry_limit;
    }
    lock.unlock();
    report_failure(status, consecutive_failures, pending);
    if (shed_unreported) report_shed(false);
    if (stopping && std::chrono::steady_clock::now() >= give_up_at) {
      // Never silent: the count of what is lost goes to the log as an error.
      report_shed(true);
      logger_->error(
          "log store {}: giving up at shutdown after {} failed attempts; {} "
          "rows (attitudes and survey stations) were not written: {}",
          path_, consecutive_failures, pending, status.message());
      return;
    }
    std::this_thread::sleep_for(backoff);
    backoff = std::min(backoff * 2, std::max(config_.max_retry_backoff, config_.retry_backoff));
    lock.lock();
  }
}

void LogWriter::report_failure(const core::Status& status, std::uint64_t consecutive,
                               std::uint64_t pending) {
  ++errors_since_log_;
  const auto now = std::chrono::steady_clock::now();
  if (consecutive != 1 && now - last_error_log_ < config_.error_log_interval) return;
  logger_->error(
      "log store {}: write failed, retrying ({} failures since the last report, {} "
      "rows pending): {}",
      path_, errors_since_log_, pending, status.message());
  errors_since_log_ = 0;
  last_error_log_ = now;
}

void LogWriter::report_shed(bool force) {
  std::uint64_t shed = 0;
  std::map<std::string, messages::SequenceTrack> ranges;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shed = shed_;
    if (shed == shed_reported_) return;
    if (!force && shed_reported_ != 0 &&
        std::chrono::steady_clock::now() - last_shed_log_ < config_.error_log_interval) {
      return;
    }
    ranges = shed_ranges_;
  }
  logger_->error(
      "log store {}: backlog of {} attitudes full: {} of the oldest waiting shed since the last "
      "report, {} in all: {}",
      path_, config_.max_backlog, shed - shed_reported_, shed,
      messages::SequenceGaps::describe_tracks(ranges, 20));
  shed_reported_ = shed;
  last_shed_log_ = std::chrono::steady_clock::now();
}

}  // namespace mwd::log_store
