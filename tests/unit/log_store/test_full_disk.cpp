// The log store and its writer on a real full file system (a small tmpfs filled to the last
// page, then freed): a transaction that fails with SQLITE_FULL leaves the file valid and the
// store's memory (gap tracker, statement) as before it, so the retried batch is written exactly
// once; a checkpoint or a close on the full disk loses nothing committed; a full backlog sheds
// the oldest attitudes, counted, and exactly those become the store's gaps.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <vector>

#include "log_store_test_support.hpp"
#include "mwd/log_store/log_writer.hpp"
#include "mwd/test/process.hpp"
#include "mwd/test/small_fs.hpp"

namespace mwd::log_store {
namespace {

using namespace std::chrono_literals;
using messages::AttitudeMsg;
using messages::SequenceGap;
using messages::SequenceTrack;
using mwd::test::eventually;
using mwd::test::SmallFs;
using test::make_attitude;
using test::open_or_fail;
using test::RawDb;

constexpr std::uint64_t kFsBytes = 2 << 20;

// Sequences [first, first + 99] and [first + 150, first + 249] of a tool: a batch with a hole of
// 50 in it, so that every commit opens a gap and every failure must forget one.
std::vector<AttitudeMsg> holed_batch(const std::string& tool, std::uint64_t first) {
  std::vector<AttitudeMsg> batch;
  for (std::uint64_t s = first; s < first + 250; ++s) {
    if (s >= first + 100 && s < first + 150) continue;
    batch.push_back(make_attitude(tool, s, static_cast<std::int64_t>(s) * 10'000'000));
  }
  return batch;
}

// (tool, first, last) of every gap.
using Ranges = std::set<std::tuple<std::string, std::uint64_t, std::uint64_t>>;
Ranges ranges_of(const std::map<std::string, SequenceTrack>& tracks) {
  Ranges out;
  for (const auto& [tool, track] : tracks) {
    for (const SequenceGap& g : track.gaps) out.emplace(tool, g.first, g.last);
  }
  return out;
}
Ranges ranges_of(const LogStore& store) {
  Ranges out;
  auto gaps = store.sequence_gaps();
  EXPECT_TRUE(gaps.ok()) << gaps.status().message();
  if (!gaps.ok()) return out;
  for (const StoredSequenceGap& g : *gaps) out.emplace(g.tool_id, g.gap.first, g.gap.last);
  return out;
}
// The tracker's whole state, to compare before and after a failure.
std::string tracker_state(const LogStore& store) {
  std::string out;
  for (const auto& [tool, track] : store.gap_tracker().tracks()) {
    out += tool + ":" + std::to_string(track.last_sequence) + "@" +
           std::to_string(track.last_t_sample_ns) + "[";
    for (const SequenceGap& g : track.gaps) {
      out += std::to_string(g.first) + "-" + std::to_string(g.last) + "," +
             std::to_string(g.t_detected_ns) + ";";
    }
    out += "]";
  }
  return out;
}

std::string integrity(const std::string& path) {
  RawDb raw(path);
  return raw.scalar("PRAGMA integrity_check");
}

TEST(LogStoreFullDisk, a_batch_refused_with_sqlite_full_is_written_exactly_once_when_retried) {
  // GIVEN a store on a 2 MiB tmpfs holding some batches, and the disk then filled
  SmallFs fs(kFsBytes);
  ASSERT_TRUE(fs.ok()) << fs.error();
  const std::string path = fs.file("log.db");
  auto store = open_or_fail(path);
  ASSERT_TRUE(store);
  std::uint64_t next = 0;
  Ranges expected_gaps;
  std::uint64_t committed = 0;
  for (int i = 0; i < 3; ++i, next += 250) {
    ASSERT_TRUE(store->append(holed_batch("tool-1", next)).ok());
    expected_gaps.emplace("tool-1", next + 100, next + 149);
    committed += 200;
  }
  ASSERT_GT(fs.fill(), 0u);
  EXPECT_EQ(fs.available_bytes(), 0u);

  // WHEN batches keep coming: the few the WAL still has room for commit, then one fails
  core::Status failed;
  std::vector<AttitudeMsg> refused;
  for (int i = 0; i < 200 && failed.ok(); ++i, next += 250) {
    std::vector<AttitudeMsg> batch = holed_batch("tool-1", next);
    const std::string before = tracker_state(*store);
    failed = store->append(batch);
    if (failed.ok()) {
      expected_gaps.emplace("tool-1", next + 100, next + 149);
      committed += 200;
      continue;
    }
    refused = batch;
    // THEN it failed as SQLITE_FULL, and the tracker is exactly as before the batch
    EXPECT_NE(failed.message().find("SQLITE_FULL"), std::string::npos) << failed.message();
    EXPECT_EQ(tracker_state(*store), before);
    // AND retried while the disk stays full, it fails the same way and changes nothing
    for (int retry = 0; retry < 3; ++retry) {
      const core::Status again = store->append(batch);
      EXPECT_NE(again.message().find("SQLITE_FULL"), std::string::npos) << again.message();
      EXPECT_EQ(tracker_state(*store), before);
    }
  }
  ASSERT_FALSE(failed.ok()) << "the full disk never refused a batch";
  const std::uint64_t refused_first = refused.front().sequence;
  EXPECT_EQ(*store->count(), committed);
  EXPECT_EQ(ranges_of(*store), expected_gaps);
  EXPECT_EQ(ranges_of(store->gap_tracker().tracks()), expected_gaps);
  EXPECT_EQ(integrity(path), "ok");

  // WHEN the space comes back and the same batch is retried, twice
  fs.free_space();
  ASSERT_TRUE(store->append(refused).ok());
  ASSERT_TRUE(store->append(refused).ok());  // a second delivery changes nothing
  expected_gaps.emplace("tool-1", refused_first + 100, refused_first + 149);
  committed += 200;

  // THEN its rows are there once, its gap once, in the table and in memory alike
  EXPECT_EQ(*store->count(), committed);
  EXPECT_EQ(ranges_of(*store), expected_gaps);
  EXPECT_EQ(ranges_of(store->gap_tracker().tracks()), expected_gaps);
  RawDb raw(path);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM (SELECT tool_id, sequence FROM attitude GROUP BY "
                       "tool_id, sequence HAVING count(*) > 1)"),
            "0");
  EXPECT_EQ(raw.scalar("SELECT max(sequence) FROM attitude"),
            std::to_string(refused.back().sequence));
  EXPECT_EQ(integrity(path), "ok");
  // AND the store goes on: the next batch after the refused one commits, and reopening loads
  // the same gaps
  ASSERT_TRUE(store->append(holed_batch("tool-1", refused_first + 250)).ok());
  expected_gaps.emplace("tool-1", refused_first + 350, refused_first + 399);
  store.reset();
  auto reopened = open_or_fail(path);
  ASSERT_TRUE(reopened);
  EXPECT_EQ(ranges_of(reopened->gap_tracker().tracks()), expected_gaps);
  EXPECT_EQ(*reopened->count(), committed + 200);
}

TEST(LogStoreFullDisk, a_store_closed_on_a_full_disk_keeps_every_committed_row_in_its_wal) {
  // GIVEN a store with committed rows and the disk full
  SmallFs fs(kFsBytes);
  ASSERT_TRUE(fs.ok()) << fs.error();
  const std::string path = fs.file("log.db");
  auto store = open_or_fail(path);
  ASSERT_TRUE(store);
  for (std::uint64_t first = 0; first < 1000; first += 250) {
    ASSERT_TRUE(store->append(holed_batch("tool-1", first)).ok());
  }
  const std::string gaps_before = tracker_state(*store);
  fs.fill();
  // WHEN it is closed (its checkpoint into the main file cannot grow it) and the space freed
  store.reset();
  EXPECT_TRUE(std::filesystem::exists(path + "-wal"));
  fs.free_space();
  // THEN the reopened store has every row and gap, and the file is sound
  auto reopened = open_or_fail(path);
  ASSERT_TRUE(reopened);
  EXPECT_EQ(*reopened->count(), 800u);
  EXPECT_EQ(tracker_state(*reopened), gaps_before);
  EXPECT_EQ(integrity(path), "ok");
}

TEST(LogStoreFullDisk, a_checkpoint_that_fails_on_a_full_disk_leaves_the_store_readable) {
  // GIVEN rows committed to the WAL only (fewer pages than the auto-checkpoint's 1000)
  SmallFs fs(4 << 20);
  ASSERT_TRUE(fs.ok()) << fs.error();
  const std::string path = fs.file("log.db");
  auto store = open_or_fail(path);
  ASSERT_TRUE(store);
  for (std::uint64_t first = 0; first < 2500; first += 250) {
    ASSERT_TRUE(store->append(holed_batch("tool-1", first)).ok());
  }
  const auto main_size = std::filesystem::file_size(path);
  fs.fill();
  // WHEN a checkpoint must grow the main file on the full disk
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  // A first read, so that the connection knows the file is in WAL mode.
  ASSERT_EQ(sqlite3_exec(db, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr),
            SQLITE_OK);
  int wal_frames = -1, copied = -1;
  const int rc =
      sqlite3_wal_checkpoint_v2(db, nullptr, SQLITE_CHECKPOINT_TRUNCATE, &wal_frames, &copied);
  // THEN it fails as a full disk, the main file keeps its size, and every row reads
  EXPECT_EQ(rc & 0xff, SQLITE_FULL)
      << sqlite3_errstr(rc) << " frames " << wal_frames << " copied " << copied << " main "
      << main_size << " -> " << std::filesystem::file_size(path) << " wal "
      << std::filesystem::file_size(path + "-wal") << " free " << fs.available_bytes();
  sqlite3_close(db);
  EXPECT_EQ(std::filesystem::file_size(path), main_size);
  EXPECT_EQ(*store->count(), 2000u);
  EXPECT_EQ(integrity(path), "ok");
  // AND once freed, the checkpoint completes and the store writes again
  fs.free_space();
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr),
            SQLITE_OK);
  EXPECT_EQ(sqlite3_wal_checkpoint_v2(db, nullptr, SQLITE_CHECKPOINT_PASSIVE, &wal_frames, &copied),
            SQLITE_OK);
  EXPECT_EQ(wal_frames, copied);
  sqlite3_close(db);
  ASSERT_TRUE(store->append(holed_batch("tool-1", 2500)).ok());
  EXPECT_EQ(*store->count(), 2200u);
  EXPECT_EQ(integrity(path), "ok");
}

class LogWriterFullDisk : public ::testing::Test {
 protected:
  LogWriterFullDisk()
      : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000)),
        logger_(std::make_shared<spdlog::logger>("log-writer-disk", sink_)) {}

  std::size_t lines_with(const std::string& text) const {
    std::size_t n = 0;
    for (const std::string& line : sink_->last_formatted()) {
      n += line.find(text) != std::string::npos ? 1 : 0;
    }
    return n;
  }

  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> logger_;
};

TEST_F(LogWriterFullDisk, a_full_backlog_sheds_the_oldest_attitudes_and_exactly_those_become_gaps) {
  // GIVEN a writer with a backlog of 600 attitudes, on a tmpfs, two tools logged
  SmallFs fs(kFsBytes);
  ASSERT_TRUE(fs.ok()) << fs.error();
  const std::string path = fs.file("log.db");
  LogWriterConfig config;
  config.batch_size = 100;
  config.max_backlog = 600;
  config.retry_backoff = 10ms;
  config.max_retry_backoff = 50ms;
  const std::vector<std::string> tools{"tool-1", "tool-2"};
  std::map<std::string, std::uint64_t> next;
  const auto enqueue_round = [&](LogWriter& writer) {
    for (const std::string& tool : tools) {
      const std::uint64_t s = next[tool]++;
      writer.enqueue(make_attitude(tool, s, static_cast<std::int64_t>(s) * 10'000'000));
    }
  };
  std::map<std::string, SequenceTrack> shed;
  LogWriterStats stats;
  {
    LogWriter writer(open_or_fail(path), config, logger_);
    for (int i = 0; i < 500; ++i) {
      enqueue_round(writer);
      if (i % 100 == 99) writer.flush();  // within the backlog while the disk has room
    }
    ASSERT_EQ(writer.stats().written, 1000u);

    // WHEN the disk fills, the writer fails, and 3000 more attitudes come (a survey station too)
    fs.fill();
    enqueue_round(writer);
    ASSERT_TRUE(eventually([&] { return writer.stats().write_errors > 0; }, 20s));
    for (int i = 0; i < 1500; ++i) enqueue_round(writer);
    messages::SurveyStationMsg station;
    station.tool_id = "tool-1";
    station.t_first_ns = 1;
    station.t_last_ns = 2;
    station.attitude = make_attitude("tool-1", 7, 2);
    writer.enqueue(station);

    // THEN the backlog holds 600 attitudes (and the station), and the rest is shed and counted
    stats = writer.stats();
    EXPECT_EQ(stats.pending, 600u + 1u);
    EXPECT_EQ(stats.enqueued, stats.written + stats.shed + stats.pending);
    EXPECT_GT(stats.shed, 2000u);
    shed = writer.shed_ranges();
    std::uint64_t shed_counted = 0;
    for (const auto& [tool, track] : shed) {
      for (const SequenceGap& g : track.gaps) shed_counted += g.size();
    }
    EXPECT_EQ(shed_counted, stats.shed);
    // AND the first shed is an error line at once; more within the interval are not logged
    ASSERT_TRUE(eventually([&] { return lines_with("backlog of 600 attitudes full") > 0; }, 20s));

    // WHEN the space comes back
    fs.free_space();
    writer.flush();
    stats = writer.stats();
    // THEN what was kept is written, an error line gave the whole shed, and the lines were few
    // (the first at once, then at most one per error_log_interval, one when writing resumed)
    EXPECT_EQ(stats.pending, 0u);
    EXPECT_EQ(stats.written + stats.shed, stats.enqueued);
    EXPECT_GE(lines_with(messages::SequenceGaps::describe_tracks(shed, 20)), 1u);
    EXPECT_LE(lines_with("backlog of 600 attitudes full"), 3u);
  }

  // AND the store's gaps are exactly the shed ranges, each tool's newest attitudes kept
  auto store = open_or_fail(path);
  ASSERT_TRUE(store);
  EXPECT_EQ(ranges_of(*store), ranges_of(shed));
  EXPECT_EQ(*store->count(), stats.written - 1);  // the station is not an attitude row
  for (const std::string& tool : tools) {
    ASSERT_EQ(shed.at(tool).gaps.size(), 1u) << tool;
    const SequenceGap& g = shed.at(tool).gaps.front();
    // The oldest waiting: right after 500, the batch being retried when the backlog filled
    EXPECT_EQ(g.first, 501u) << tool;
    // ... and the newest kept: the backlog less that batch, shared by the two tools
    EXPECT_EQ(next[tool] - 1 - g.last, (config.max_backlog - tools.size()) / tools.size()) << tool;
    RawDb raw(path);
    // every sequence but the shed ones, once
    EXPECT_EQ(
        raw.scalar("SELECT count(DISTINCT sequence) FROM attitude WHERE tool_id = '" + tool + "'"),
        std::to_string(next[tool] - g.size()));
    EXPECT_EQ(raw.scalar("SELECT count(*) FROM attitude WHERE tool_id = '" + tool +
                         "' AND sequence BETWEEN " + std::to_string(g.first) + " AND " +
                         std::to_string(g.last)),
              "0");
    EXPECT_EQ(raw.scalar("SELECT max(sequence) FROM attitude WHERE tool_id = '" + tool + "'"),
              std::to_string(next[tool] - 1));
  }
  auto stations = store->query_survey_stations({});
  ASSERT_TRUE(stations.ok());
  EXPECT_EQ(stations->size(), 1u);  // never shed
  EXPECT_EQ(integrity(path), "ok");
}

TEST_F(LogWriterFullDisk, a_backlog_full_for_long_keeps_the_newest_shed_ranges_and_counts_all) {
  // GIVEN a writer with a backlog of 10 attitudes on a full disk
  SmallFs fs(kFsBytes);
  ASSERT_TRUE(fs.ok()) << fs.error();
  LogWriterConfig config;
  config.batch_size = 10;
  config.max_backlog = 10;
  config.retry_backoff = 10ms;
  config.max_retry_backoff = 50ms;
  LogWriter writer(open_or_fail(fs.file("log.db")), config, logger_);
  fs.fill();
  // (attitudes of another tool until a write has failed: SQLite may still have room in its
  // files; from then the writer retries that batch and writes nothing else)
  std::uint64_t filler = 0;
  ASSERT_TRUE(eventually(
      [&] {
        writer.enqueue(make_attitude("filler", filler++, 0));
        return writer.stats().write_errors > 0;
      },
      20s, 1ms));
  const std::uint64_t written_before = writer.stats().written;
  // WHEN more attitudes come than the backlog holds, every other sequence (so that each shed
  // one is a range of its own, as when batches are written between sheds)
  constexpr std::uint64_t kCount = LogWriter::kShedRangesKept + 500 + 10;
  for (std::uint64_t n = 1; n < kCount; ++n) {
    writer.enqueue(make_attitude("tool-1", 2 * n, static_cast<std::int64_t>(n) * 10'000'000));
  }
  // THEN every shed attitude is counted, the newest kShedRangesKept ranges are kept, one each,
  // and the older ones are counted as forgotten
  const LogWriterStats stats = writer.stats();
  EXPECT_EQ(stats.written, written_before);
  EXPECT_EQ(stats.written + stats.shed + stats.pending, filler + kCount - 1);
  const auto shed = writer.shed_ranges();
  std::uint64_t filler_shed = 0;
  if (shed.count("filler") != 0) {
    for (const SequenceGap& g : shed.at("filler").gaps) filler_shed += g.size();
  }
  ASSERT_EQ(shed.count("tool-1"), 1u);
  const auto& gaps = shed.at("tool-1").gaps;
  ASSERT_EQ(gaps.size(), LogWriter::kShedRangesKept);
  EXPECT_EQ(stats.shed_ranges_forgotten, stats.shed - filler_shed - LogWriter::kShedRangesKept);
  // Shed oldest first: the kept ranges are the last ones shed, one sequence each, in order,
  // none missing between them; the newest is at most the last that came.
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    ASSERT_EQ(gaps[i].first, gaps[i].last) << i;
    if (i > 0) {
      ASSERT_EQ(gaps[i].first, gaps[i - 1].first + 2) << i;
    }
  }
  EXPECT_LE(gaps.back().last, 2 * (kCount - 1));
  // The forgotten ones are the oldest: at least that many sequences came before the first kept.
  EXPECT_GE(gaps.front().first, 2 * stats.shed_ranges_forgotten);
  fs.free_space();
  writer.flush();
  EXPECT_EQ(writer.stats().written, stats.written + stats.pending);
}

TEST_F(LogWriterFullDisk, a_store_that_cannot_be_opened_on_a_full_disk_is_opened_once_freed) {
  // GIVEN a disk full before the store exists, and a writer that opens the store itself
  SmallFs fs(kFsBytes);
  ASSERT_TRUE(fs.ok()) << fs.error();
  const std::string path = fs.file("log.db");
  fs.fill();
  LogStoreConfig store_config;
  store_config.path = path;
  ASSERT_FALSE(LogStore::open(store_config).ok());
  EXPECT_TRUE(file_system_full(path));
  LogWriterConfig config;
  config.retry_backoff = 10ms;
  config.max_retry_backoff = 50ms;
  {
    LogWriter writer([&] { return LogStore::open(store_config); }, path, config, logger_);
    // WHEN attitudes come while it cannot open, then the space comes back
    for (std::uint64_t s = 0; s < 300; ++s) {
      writer.enqueue(make_attitude("tool-1", s, static_cast<std::int64_t>(s) * 10'000'000));
    }
    ASSERT_TRUE(eventually([&] { return writer.stats().write_errors >= 2; }, 20s));
    EXPECT_EQ(writer.stats().pending, 300u);
    fs.free_space();
    EXPECT_FALSE(file_system_full(path));
    writer.flush();
    // THEN it opened the store and wrote everything held, once
    EXPECT_EQ(writer.stats().written, 300u);
    EXPECT_EQ(writer.stats().shed, 0u);
  }
  EXPECT_EQ(lines_with("log store " + path + ": opened"), 1u);
  RawDb raw(path);
  EXPECT_EQ(raw.scalar("SELECT count(DISTINCT sequence) FROM attitude"), "300");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM sequence_gap"), "0");
}

}  // namespace
}  // namespace mwd::log_store
