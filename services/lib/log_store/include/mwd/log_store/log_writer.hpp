#pragma once
// Writes attitudes and survey stations to a LogStore from a background thread, so that the caller
// (a bus callback) never waits for SQLite.
//
// The thread takes batches (up to batch_size, or what arrived within flush_interval of the
// first) and writes each in one transaction. When a write fails (SQLITE_BUSY, disk full, I/O
// error) it logs the error (rate-limited), counts it, backs off and retries the SAME batch, so
// the order of enqueue() calls is the order of the rows. While the store keeps failing, the
// backlog grows (stats().pending says how far behind it is), up to max_backlog attitudes.
//
// Beyond that the oldest attitudes waiting are shed, one per attitude enqueued, counted
// (stats().shed) and kept as sequence ranges per tool (shed_ranges()): the newest attitudes are
// what the rig needs when the disk comes back, and a range shed from between written rows becomes
// the store's sequence gap, exactly, once writing resumes. Survey stations are never shed: a
// few per hour, each one a measurement that cannot be taken again.
//
// The other loss is shutdown: the destructor keeps retrying for shutdown_retry_limit, then
// gives up and logs, as an error, how many attitudes were not written.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/logger.h>

#include "mwd/log_store/log_store.hpp"
#include "mwd/messages/messages.hpp"

namespace mwd::log_store {

struct LogWriterConfig {
  std::size_t batch_size = 256;                   // rows per transaction, at most (0 counts as 1)
  std::chrono::milliseconds flush_interval{200};  // how long a started batch waits to fill
  std::chrono::milliseconds retry_backoff{100};   // first wait after a failed write; doubles
  std::chrono::milliseconds max_retry_backoff{2000};      // ... up to this
  std::chrono::milliseconds error_log_interval{5000};     // at most one error log line per interval
  std::chrono::milliseconds shutdown_retry_limit{30000};  // the destructor's patience
  // Attitudes held (queued and in the batch being written) while the store fails; raised to
  // batch_size if below. About 220 bytes each in the queue (sizeof(AttitudeMsg) is 208 with
  // short ids): the default is some 220 MB, 55 minutes of 3 tools at 100 Hz.
  std::size_t max_backlog = 1'000'000;
};

struct LogWriterStats {
  std::uint64_t enqueued = 0;
  std::uint64_t written = 0;
  std::uint64_t write_errors = 0;  // failed write (or deferred open) attempts, each retried
  std::uint64_t shed = 0;          // attitudes dropped, oldest first, over max_backlog
  std::uint64_t pending = 0;       // enqueued - written - shed
  // Shed ranges no longer kept in shed_ranges() (beyond kShedRangesKept of a tool; the log
  // store's gap table still has every one).
  std::uint64_t shed_ranges_forgotten = 0;
};

class LogWriter {
 public:
  using StoreOpener = std::function<core::Result<std::unique_ptr<LogStore>>()>;

  // store must not be null. logger may be null (spdlog's default logger is used).
  LogWriter(std::unique_ptr<LogStore> store, LogWriterConfig config,
            std::shared_ptr<spdlog::logger> logger);
  // A store that cannot be opened yet (its disk is full at start): the writer thread calls open
  // until it succeeds, each failure counted and retried as a failed write, while the backlog
  // holds what arrives. path names the store in the log.
  LogWriter(StoreOpener open, std::string path, LogWriterConfig config,
            std::shared_ptr<spdlog::logger> logger);
  // Flushes everything still queued, retrying (see shutdown_retry_limit), then closes the store.
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // O(1): copies the message into the queue; sheds the oldest waiting attitude when the backlog
  // is full. Never blocks on SQLite. Thread-safe.
  void enqueue(const messages::AttitudeMsg& attitude);
  // The same for a survey station (written after the attitudes queued before it; a station
  // delivered twice is kept once by the store).
  void enqueue(const messages::SurveyStationMsg& station);

  LogWriterStats stats() const;
  // The store's open sequence gaps as of the last write, per tool that has any (a gap that opens,
  // shrinks or goes is also logged: a warning when sequences go missing, info when filled).
  std::map<std::string, messages::SequenceTrack> sequence_gaps() const;
  // What was shed, per tool: the ranges of sequences as they were taken out of the backlog
  // (in each track's gaps; first and last only), the newest kShedRangesKept of each tool.
  std::map<std::string, messages::SequenceTrack> shed_ranges() const;
  static constexpr std::size_t kShedRangesKept = 1000;

  // Waits until everything enqueued before the call is written (however long that takes).
  void flush();
  // The same with a limit; true when everything enqueued before the call was written.
  bool flush_for(std::chrono::milliseconds timeout);

 private:
  void run();
  // The writer thread's first step with a deferred store; then the gaps it already has.
  core::Status open_store();
  void take_initial_gaps();
  struct Batch {
    std::vector<messages::AttitudeMsg> attitudes;
    std::deque<messages::SurveyStationMsg> stations;
    bool empty() const { return attitudes.empty() && stations.empty(); }
  };
  void take_batch(std::unique_lock<std::mutex>& lock, Batch& batch);
  // Writes what the batch holds, removing what was written; the first failure stops it.
  core::Status write(Batch& batch, std::unique_lock<std::mutex>& lock);
  // After a write that changed the store's gaps: logs what changed and takes the new view.
  void take_gaps();
  // Rate-limited: the first failure of a run, then at most one line per error_log_interval.
  void report_failure(const core::Status& status, std::uint64_t consecutive, std::uint64_t pending);
  // Drops the oldest attitude waiting, counting it and its range (the lock held).
  void shed_oldest();
  // The attitudes shed since the last report, with every range so far, as one error line; at
  // most one per error_log_interval unless forced (the writer thread, lock not held).
  void report_shed(bool force);

  std::unique_ptr<LogStore> store_;  // used by the writer thread only (null until opened)
  StoreOpener opener_;
  const std::string path_;
  const LogWriterConfig config_;
  std::shared_ptr<spdlog::logger> logger_;

  mutable std::mutex mutex_;
  std::condition_variable work_cv_;     // the writer waits for work, or for a stop
  std::condition_variable written_cv_;  // flush() waits for progress
  std::deque<messages::AttitudeMsg> queue_;
  std::deque<messages::SurveyStationMsg> stations_;
  std::uint64_t enqueued_ = 0;
  std::uint64_t written_ = 0;
  std::uint64_t write_errors_ = 0;
  std::uint64_t shed_ = 0;
  std::size_t in_flight_ = 0;       // attitudes of the batch being written
  std::uint64_t flush_target_ = 0;  // a flush() waits until written_ + shed_ reaches it
  std::map<std::string, messages::SequenceTrack> gaps_;  // tools with gaps only
  std::map<std::string, messages::SequenceTrack> shed_ranges_;
  std::uint64_t shed_ranges_forgotten_ = 0;
  bool stop_ = false;
  // Touched by the writer thread only.
  std::chrono::steady_clock::time_point last_error_log_{};
  std::uint64_t errors_since_log_ = 0;
  std::uint64_t gap_revision_ = 0;
  std::uint64_t shed_reported_ = 0;  // read under the lock, written by the writer thread
  std::chrono::steady_clock::time_point last_shed_log_{};

  std::thread thread_;  // last: starts after everything above is initialized
};

}  // namespace mwd::log_store
