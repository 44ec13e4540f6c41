#pragma once
// Decouples receiving from writing: receive threads hand samples to on_sample (a lock and a
// move, never disk I/O), one writer thread drains them into a RecordWriter and ticks it (so
// chunks reach the disk at least every flush interval even when nothing arrives).
//
// The queue is unbounded on purpose: a recorder that drops samples under a burst is worse than
// one that uses memory for a while; the high-water mark is reported. A write that fails is
// counted as dropped and logged; after a kIoError the writer stays failed, so every later
// sample is dropped and counted too.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include <spdlog/logger.h>

#include "mwd/recorder/record_writer.hpp"

namespace mwd::recorder {

class RecordQueue final : public SampleSink {
 public:
  RecordQueue(std::unique_ptr<RecordWriter> writer, std::shared_ptr<spdlog::logger> logger);
  ~RecordQueue() override;
  RecordQueue(const RecordQueue&) = delete;
  RecordQueue& operator=(const RecordQueue&) = delete;

  void on_sample(ReceivedSample&& sample) override;

  // Writes everything queued, then closes the file (summary and all). Call once receiving
  // has stopped; returns the close status if it failed (it names the first failure and how the
  // file ended), else the first write failure.
  core::Status finish();

  // Whether a write or flush has failed (the file takes nothing more: time to stop).
  bool failed() const;
  std::uint64_t queued_total() const;
  std::uint64_t dropped() const;
  std::size_t high_water() const;
  const RecordWriter& writer() const { return *writer_; }

 private:
  void run();

  std::unique_ptr<RecordWriter> writer_;
  std::shared_ptr<spdlog::logger> logger_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<ReceivedSample> queue_;
  std::uint64_t queued_total_ = 0;
  std::uint64_t dropped_ = 0;
  std::size_t high_water_ = 0;
  core::Status first_failure_;
  bool stopping_ = false;
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace mwd::recorder
