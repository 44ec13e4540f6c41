#include "mwd/recorder/record_queue.hpp"

#include <utility>

#include "mwd/runtime/clock.hpp"

namespace mwd::recorder {
namespace {

// How often the writer thread wakes with nothing to write, to flush on time.
constexpr auto kIdleWake = std::chrono::milliseconds(100);

}  // namespace

RecordQueue::RecordQueue(std::unique_ptr<RecordWriter> writer,
                         std::shared_ptr<spdlog::logger> logger)
    : writer_(std::move(writer)), logger_(std::move(logger)) {
  thread_ = std::thread([this] { run(); });
}

RecordQueue::~RecordQueue() {
  (void)finish();
}

void RecordQueue::on_sample(ReceivedSample&& sample) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) {
      // Arrived after the file was closed: counted, never silently lost.
      ++dropped_;
      return;
    }
    queue_.push_back(std::move(sample));
    ++queued_total_;
    if (queue_.size() > high_water_) high_water_ = queue_.size();
  }
  wake_.notify_one();
}

void RecordQueue::run() {
  std::deque<ReceivedSample> batch;
  for (;;) {
    bool stop = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, kIdleWake, [this] { return stopping_ || !queue_.empty(); });
      batch.swap(queue_);
      stop = stopping_;
    }
    std::uint64_t failed = 0;
    for (const ReceivedSample& sample : batch) {
      if (core::Status status = writer_->write(sample); !status.ok()) {
        ++failed;
        const std::lock_guard<std::mutex> lock(mutex_);
        if (first_failure_.ok()) {
          first_failure_ = status;
          logger_->error("writing the recording failed: {}", status.message());
        }
      }
    }
    batch.clear();
    if (core::Status status = writer_->tick(runtime::monotonic_ns()); !status.ok()) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (first_failure_.ok()) {
        first_failure_ = status;
        logger_->error("flushing the recording failed: {}", status.message());
      }
    }
    if (failed > 0) {
      const std::lock_guard<std::mutex> lock(mutex_);
      dropped_ += failed;
    }
    if (stop) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.empty()) return;
    }
  }
}

core::Status RecordQueue::finish() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return first_failure_;
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  // What arrived while the thread stopped is written too; later arrivals count as dropped.
  std::deque<ReceivedSample> rest;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    rest.swap(queue_);
    finished_ = true;
  }
  std::uint64_t failed = 0;
  core::Status failure;
  for (const ReceivedSample& sample : rest) {
    if (core::Status status = writer_->write(sample); !status.ok()) {
      ++failed;
      if (failure.ok()) failure = status;
    }
  }
  core::Status closed = writer_->close();
  const std::lock_guard<std::mutex> lock(mutex_);
  dropped_ += failed;
  if (first_failure_.ok() && !failure.ok()) first_failure_ = failure;
  // A failed close says the first failure and how the file ended: the fuller account.
  if (!closed.ok()) first_failure_ = closed;
  return first_failure_;
}

bool RecordQueue::failed() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return !first_failure_.ok();
}

std::uint64_t RecordQueue::queued_total() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return queued_total_;
}
std::uint64_t RecordQueue::dropped() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}
std::size_t RecordQueue::high_water() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return high_water_;
}

}  // namespace mwd::recorder
