// The background writer on a real SQLite file: nothing lost, order kept, retries through a lock
// that another connection holds, flush on destruction.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "log_store_test_support.hpp"
#include "mwd/log_store/log_writer.hpp"

namespace mwd::log_store {
namespace {

using namespace std::chrono_literals;
using test::make_attitude;
using test::RawDb;
using test::TempDir;

std::unique_ptr<LogStore> open_store(const std::string& path, int busy_timeout_ms) {
  LogStoreConfig config;
  config.path = path;
  config.busy_timeout_ms = busy_timeout_ms;
  auto store = LogStore::open(config);
  EXPECT_TRUE(store.ok()) << store.status().message();
  return store.ok() ? std::move(store).value() : nullptr;
}

std::size_t count_containing(const std::vector<std::string>& lines, const std::string& text) {
  std::size_t n = 0;
  for (const std::string& line : lines) n += line.find(text) != std::string::npos ? 1 : 0;
  return n;
}

class LogWriterTest : public ::testing::Test {
 protected:
  LogWriterTest()
      : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000)),
        logger_(std::make_shared<spdlog::logger>("log-writer-test", sink_)) {
    logger_->set_level(spdlog::level::info);
  }

  TempDir dir_;
  std::string path_ = dir_.file("attitude.db");
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> logger_;
};

TEST_F(LogWriterTest, writes_every_attitude_from_several_producers_in_order) {
  // GIVEN a writer and four producer threads, one per tool, 2500 attitudes each
  constexpr int kTools = 4;
  constexpr std::uint64_t kPerTool = 2500;
  {
    LogWriterConfig config;  // the defaults: batches of 256 or 200 ms
    LogWriter writer(open_store(path_, 5000), config, logger_);
    std::vector<std::thread> producers;
    for (int t = 0; t < kTools; ++t) {
      producers.emplace_back([&writer, t] {
        const std::string tool = "TOOL" + std::to_string(t);
        for (std::uint64_t i = 0; i < kPerTool; ++i) {
          writer.enqueue(make_attitude(tool, i, static_cast<std::int64_t>(i) * 1'000'000));
        }
      });
    }
    for (std::thread& producer : producers) producer.join();

    // WHEN flushed
    writer.flush();

    // THEN all 10000 are counted as written, none pending, no errors
    const LogWriterStats stats = writer.stats();
    EXPECT_EQ(stats.enqueued, kTools * kPerTool);
    EXPECT_EQ(stats.written, kTools * kPerTool);
    EXPECT_EQ(stats.pending, 0u);
    EXPECT_EQ(stats.write_errors, 0u);
  }
  // AND the file holds them all, each tool's in the order it enqueued them
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM attitude"), std::to_string(kTools * kPerTool));
  for (int t = 0; t < kTools; ++t) {
    const auto rows = raw.rows("SELECT sequence FROM attitude WHERE tool_id = 'TOOL" +
                               std::to_string(t) + "' ORDER BY id");
    ASSERT_EQ(rows.size(), kPerTool);
    for (std::uint64_t i = 0; i < kPerTool; ++i) {
      ASSERT_EQ(rows[i][0], std::to_string(i)) << "tool " << t << " row " << i;
    }
  }
  // AND no transaction was larger than a batch
  EXPECT_LE(std::stoi(raw.scalar(
                "SELECT max(n) FROM (SELECT count(*) AS n FROM attitude GROUP BY t_logged_ns)")),
            256);
}

TEST_F(LogWriterTest, retries_the_same_batch_through_a_locked_database_and_loses_nothing) {
  // GIVEN a store with a short busy timeout, and another connection holding the write lock
  auto store = open_store(path_, 5);
  ASSERT_NE(store, nullptr);
  RawDb locker(path_);
  locker.exec("BEGIN EXCLUSIVE");

  LogWriterConfig config;
  config.batch_size = 100;
  config.flush_interval = std::chrono::hours(1);  // batches are exactly full: their size shows
  config.retry_backoff = 5ms;
  config.max_retry_backoff = 20ms;
  config.error_log_interval = std::chrono::hours(1);
  constexpr std::uint64_t kCount = 1000;
  std::vector<std::string> expected_order;
  {
    LogWriter writer(std::move(store), config, logger_);
    for (std::uint64_t i = 0; i < kCount; ++i) {
      const std::string tool = "T" + std::to_string(i % 3);
      writer.enqueue(make_attitude(tool, i, static_cast<std::int64_t>(i)));
      expected_order.push_back(tool + "/" + std::to_string(i));
    }

    // WHEN the writer has failed a few times
    for (int i = 0; i < 60000 && writer.stats().write_errors < 3; ++i) {
      std::this_thread::sleep_for(1ms);
    }
    // THEN the failures are counted, nothing is written, everything is pending
    LogWriterStats stats = writer.stats();
    ASSERT_GE(stats.write_errors, 3u);
    EXPECT_EQ(stats.written, 0u);
    EXPECT_EQ(stats.pending, kCount);
    EXPECT_FALSE(writer.flush_for(20ms));  // the lock is still held: it cannot have finished
    EXPECT_EQ(locker.scalar("SELECT count(*) FROM attitude"), "0");

    // WHEN the lock is released
    locker.exec("COMMIT");
    writer.flush();

    // THEN everything is written
    stats = writer.stats();
    EXPECT_EQ(stats.written, kCount);
    EXPECT_EQ(stats.pending, 0u);
    EXPECT_GE(stats.write_errors, 3u);
  }
  // AND the rows are in exactly the order of enqueue, in full batches
  const auto rows = locker.rows("SELECT tool_id, sequence FROM attitude ORDER BY id");
  ASSERT_EQ(rows.size(), kCount);
  for (std::size_t i = 0; i < kCount; ++i) {
    ASSERT_EQ(rows[i][0] + "/" + rows[i][1], expected_order[i]) << "row " << i;
  }
  EXPECT_EQ(locker.scalar("SELECT count(DISTINCT t_logged_ns) FROM attitude"), "10");
  EXPECT_EQ(
      locker.scalar("SELECT max(n) FROM (SELECT count(*) AS n FROM attitude GROUP BY t_logged_ns)"),
      "100");
  // AND the failures were logged once (rate-limited), with the cause, and the recovery too
  const std::vector<std::string> lines = sink_->last_formatted();
  EXPECT_EQ(count_containing(lines, "write failed"), 1u);
  EXPECT_EQ(count_containing(lines, "SQLITE_BUSY"), 1u);
  EXPECT_EQ(count_containing(lines, "writing again after"), 1u);
}

TEST_F(LogWriterTest, destructor_writes_everything_still_queued) {
  // GIVEN a writer whose batches would wait an hour to fill
  LogWriterConfig config;
  config.batch_size = 1'000'000;
  config.flush_interval = std::chrono::hours(1);
  {
    LogWriter writer(open_store(path_, 5000), config, logger_);
    for (std::uint64_t i = 0; i < 777; ++i) writer.enqueue(make_attitude("T1", i, 0));
    // WHEN it is destroyed without a flush
  }
  // THEN every attitude is in the file
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM attitude"), "777");
  EXPECT_EQ(raw.scalar("SELECT max(sequence) FROM attitude"), "776");
}

TEST_F(LogWriterTest, flush_writes_a_partial_batch_without_waiting_for_the_interval) {
  // GIVEN a writer whose batches would wait an hour to fill, and three attitudes
  LogWriterConfig config;
  config.batch_size = 1000;
  config.flush_interval = std::chrono::hours(1);
  LogWriter writer(open_store(path_, 5000), config, logger_);
  for (std::uint64_t i = 0; i < 3; ++i) writer.enqueue(make_attitude("T1", i, 0));
  // WHEN flushed THEN they are written long before the interval is over
  EXPECT_TRUE(writer.flush_for(std::chrono::minutes(1)));
  EXPECT_EQ(writer.stats().written, 3u);
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM attitude"), "3");
}

}  // namespace
}  // namespace mwd::log_store
