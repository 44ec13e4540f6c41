#include "mwd/log_store/log_writer.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

#include <spdlog/spdlog.h>

namespace mwd::log_store {

LogWriter::LogWriter(std::unique_ptr<LogStore> store, LogWriterConfig config,
                     std::shared_ptr<spdlog::logger> logger)
    : store_(std::move(store)),
      config_([&config] {
        config.batch_size = std::max<std::size_t>(config.batch_size, 1);
        return config;
      }()),
      logger_(logger ? std::move(logger) : spdlog::default_logger()),
      thread_([this] { run(); }) {}

LogWriter::~LogWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_one();
  thread_.join();
}

void LogWriter::enqueue(const transport::AttitudeMsg& attitude) {
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(attitude);
    ++enqueued_;
    // The writer waits either for a first row or for a full batch: wake it for those only.
    wake = queue_.size() == 1 || queue_.size() >= config_.batch_size;
  }
  if (wake) work_cv_.notify_one();
}

LogWriterStats LogWriter::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {enqueued_, written_, write_errors_, enqueued_ - written_};
}

void LogWriter::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = enqueued_;
  flush_target_ = std::max(flush_target_, target);
  work_cv_.notify_one();
  written_cv_.wait(lock, [&] { return written_ >= target; });
}

bool LogWriter::flush_for(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = enqueued_;
  flush_target_ = std::max(flush_target_, target);
  work_cv_.notify_one();
  return written_cv_.wait_for(lock, timeout, [&] { return written_ >= target; });
}

void LogWriter::take_batch(std::unique_lock<std::mutex>& lock,
                           std::vector<transport::AttitudeMsg>& batch) {
  // A batch is full, or as full as flush_interval after its first row made it, or whatever
  // is there when someone waits for it (flush, shutdown).
  work_cv_.wait_for(lock, config_.flush_interval, [this] {
    return stop_ || queue_.size() >= config_.batch_size || flush_target_ > written_;
  });
  const std::size_t n = std::min(config_.batch_size, queue_.size());
  batch.assign(std::make_move_iterator(queue_.begin()),
               std::make_move_iterator(queue_.begin() + static_cast<std::ptrdiff_t>(n)));
  queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
}

void LogWriter::run() {
  std::vector<transport::AttitudeMsg> batch;
  std::uint64_t consecutive_failures = 0;
  std::chrono::milliseconds backoff = config_.retry_backoff;
  std::chrono::steady_clock::time_point give_up_at{};
  bool stopping = false;

  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (batch.empty()) {
      work_cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopped and everything written
      take_batch(lock, batch);
    }
    lock.unlock();
    const core::Status status = store_->append(batch);
    lock.lock();

    if (status.ok()) {
      written_ += batch.size();
      batch.clear();
      written_cv_.notify_all();
      if (consecutive_failures > 0) {
        lock.unlock();
        logger_->info("log store {}: writing again after {} failed attempts", store_->path(),
                      consecutive_failures);
        lock.lock();
        consecutive_failures = 0;
        errors_since_log_ = 0;
        last_error_log_ = {};
        backoff = config_.retry_backoff;
      }
      continue;
    }

    ++write_errors_;
    ++consecutive_failures;
    const std::uint64_t pending = enqueued_ - written_;
    if (stop_ && !stopping) {
      stopping = true;
      give_up_at = std::chrono::steady_clock::now() + config_.shutdown_retry_limit;
    }
    lock.unlock();
    report_failure(status, consecutive_failures, pending);
    if (stopping && std::chrono::steady_clock::now() >= give_up_at) {
      // Never silent: the count of what is lost goes to the log as an error.
      logger_->error(
          "log store {}: giving up at shutdown after {} failed attempts; {} "
          "attitudes were not written: {}",
          store_->path(), consecutive_failures, pending, status.message());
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
      "attitudes pending): {}",
      store_->path(), errors_since_log_, pending, status.message());
  errors_since_log_ = 0;
  last_error_log_ = now;
}

}  // namespace mwd::log_store
