// Sequence gaps: the tracker's rules (messages::SequenceGaps), and the log store keeping them in
// sequence_gap with every append, across a reopen, and from the rows of a version 5 file.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "log_store_test_support.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/messages/sequence_gaps.hpp"

namespace mwd::log_store {
namespace {

using messages::SequenceEvent;
using messages::SequenceGap;
using messages::SequenceGaps;
using test::LogStoreTest;
using test::make_attitude;
using test::open_or_fail;
using test::RawDb;

constexpr std::int64_t kPeriod = 10'000'000;  // 100 Hz

std::int64_t t_of(std::uint64_t sequence) {
  return static_cast<std::int64_t>(sequence) * kPeriod;
}

SequenceEvent see(SequenceGaps& gaps, std::uint64_t sequence, std::int64_t offset_ns = 0) {
  return gaps.observe("tool-1", sequence, t_of(sequence) + offset_ns, 777);
}

TEST(SequenceGaps, a_skip_opens_a_gap_of_exactly_the_missing_sequences) {
  SequenceGaps gaps;
  EXPECT_EQ(see(gaps, 100), SequenceEvent::kFirst);  // nothing before the first counts
  EXPECT_EQ(see(gaps, 101), SequenceEvent::kNext);
  EXPECT_EQ(see(gaps, 105), SequenceEvent::kGapOpened);
  EXPECT_EQ(see(gaps, 107), SequenceEvent::kGapOpened);
  ASSERT_EQ(gaps.gaps("tool-1").size(), 2u);
  EXPECT_EQ(gaps.gaps("tool-1")[0], (SequenceGap{102, 104, t_of(101), t_of(105), 777}));
  EXPECT_EQ(gaps.gaps("tool-1")[1], (SequenceGap{106, 106, t_of(105), t_of(107), 777}));
  EXPECT_EQ(gaps.missing(), 4u);
  EXPECT_EQ(gaps.describe(), "tool-1:102-104,106");
}

TEST(SequenceGaps, late_sequences_shrink_split_and_remove_their_gap) {
  SequenceGaps gaps;
  see(gaps, 0);
  see(gaps, 10);  // 1-9 missing
  EXPECT_EQ(see(gaps, 1), SequenceEvent::kGapFilled);
  EXPECT_EQ(gaps.describe(), "tool-1:2-9");
  EXPECT_EQ(see(gaps, 9), SequenceEvent::kGapFilled);
  EXPECT_EQ(gaps.describe(), "tool-1:2-8");
  EXPECT_EQ(see(gaps, 5), SequenceEvent::kGapFilled);
  EXPECT_EQ(gaps.describe(), "tool-1:2-4,6-8");
  EXPECT_EQ(gaps.gaps("tool-1")[0].t_after_ns, t_of(5));
  EXPECT_EQ(gaps.gaps("tool-1")[1].t_before_ns, t_of(5));
  for (std::uint64_t s : {2u, 3u, 4u, 6u, 7u, 8u})
    EXPECT_EQ(see(gaps, s), SequenceEvent::kGapFilled);
  EXPECT_EQ(gaps.describe(), "");
  EXPECT_EQ(gaps.missing(), 0u);
  EXPECT_EQ(see(gaps, 5), SequenceEvent::kDuplicate);  // filled once only
}

TEST(SequenceGaps, a_numbering_restart_opens_no_gap_and_does_not_fill_old_ones) {
  SequenceGaps gaps;
  see(gaps, 0);
  see(gaps, 1);
  see(gaps, 900);  // 2-899 missing
  // The acquisition restarts from 0, sampling after the last sample of the first run
  const std::int64_t later = t_of(1000);
  EXPECT_EQ(see(gaps, 0, later), SequenceEvent::kRestart);
  EXPECT_EQ(see(gaps, 1, later), SequenceEvent::kNext);
  // Sequence 2 of the new run is not sequence 2 of the old one: the old gap stays whole
  EXPECT_EQ(see(gaps, 2, later), SequenceEvent::kNext);
  EXPECT_EQ(gaps.describe(), "tool-1:2-899");
  // A re-delivery of the old run's sequence 50 still fills its gap
  EXPECT_EQ(see(gaps, 50), SequenceEvent::kGapFilled);
  EXPECT_EQ(gaps.describe(), "tool-1:2-49,51-899");
  // And one of its samples seen before is a duplicate, though its number is above the new run's
  EXPECT_EQ(see(gaps, 900), SequenceEvent::kDuplicate);
  EXPECT_EQ(gaps.describe(), "tool-1:2-49,51-899");
}

TEST(SequenceGaps, the_description_names_each_tool_and_stops_after_the_limit) {
  SequenceGaps gaps;
  for (const char* tool : {"b", "a"}) {
    for (std::uint64_t s : {0u, 2u, 4u, 6u}) gaps.observe(tool, s, t_of(s), 1);
  }
  EXPECT_EQ(gaps.describe(), "a:1,3,5;b:1,3,5");
  EXPECT_EQ(gaps.describe(4), "a:1,3,5;b:1;...(+2)");
  EXPECT_EQ(gaps.gap_count(), 6u);
}

std::vector<messages::AttitudeMsg> attitudes(const std::string& tool,
                                             const std::vector<std::uint64_t>& sequences) {
  std::vector<messages::AttitudeMsg> batch;
  for (std::uint64_t s : sequences) batch.push_back(make_attitude(tool, s, t_of(s)));
  return batch;
}

TEST_F(LogStoreTest, appended_rows_keep_the_gap_table_exact_across_a_reopen) {
  {
    auto store = open_or_fail(path_);
    ASSERT_NE(store, nullptr);
    // GIVEN tool-1 logged 0-9 then 20-24 (10-19 missing), tool-2 0-4 without a gap
    ASSERT_TRUE(store->append(attitudes("tool-1", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9})).ok());
    ASSERT_TRUE(store->append(attitudes("tool-1", {20, 21, 22, 23, 24})).ok());
    ASSERT_TRUE(store->append(attitudes("tool-2", {0, 1, 2, 3, 4})).ok());
    // AND a batch repeating rows already logged (a gateway given the solver's history again)
    const std::uint64_t revision = store->gap_revision();
    ASSERT_TRUE(store->append(attitudes("tool-1", {21, 22})).ok());
    EXPECT_EQ(store->gap_revision(), revision);
    auto gaps = store->sequence_gaps();
    ASSERT_TRUE(gaps.ok()) << gaps.status().message();
    ASSERT_EQ(gaps->size(), 1u);
    EXPECT_EQ((*gaps)[0].tool_id, "tool-1");
    EXPECT_EQ((*gaps)[0].gap.first, 10u);
    EXPECT_EQ((*gaps)[0].gap.last, 19u);
    EXPECT_EQ((*gaps)[0].gap.t_before_ns, t_of(9));
    EXPECT_EQ((*gaps)[0].gap.t_after_ns, t_of(20));
    EXPECT_GT((*gaps)[0].gap.t_detected_ns, 0);
  }
  // WHEN the store is reopened (a restarted gateway) and 25 arrives, then 12 late
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->gap_tracker().describe(), "tool-1:10-19");
  ASSERT_TRUE(store->append(attitudes("tool-1", {25, 12, 27})).ok());
  // THEN 25 continues the run, 12 splits the gap, 26 is a new one
  EXPECT_EQ(store->gap_tracker().describe(), "tool-1:10-11,13-19,26");
  RawDb raw(path_);
  EXPECT_EQ(raw.rows("SELECT tool_id, first_missing, last_missing FROM sequence_gap ORDER BY "
                     "first_missing"),
            (std::vector<std::vector<std::string>>{
                {"tool-1", "10", "11"}, {"tool-1", "13", "19"}, {"tool-1", "26", "26"}}));
  EXPECT_EQ(raw.rows("SELECT tool_id, last_sequence FROM sequence_track ORDER BY tool_id"),
            (std::vector<std::vector<std::string>>{{"tool-1", "27"}, {"tool-2", "4"}}));
  // AND a store reading the file only sees the same
  LogStoreConfig config;
  config.path = path_;
  config.read_only = true;
  auto reader = LogStore::open(config);
  ASSERT_TRUE(reader.ok());
  auto listed = (*reader)->sequence_gaps("tool-1");
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 3u);
  EXPECT_EQ((*listed)[1].gap.first, 13u);
  EXPECT_EQ((*listed)[1].gap.t_before_ns, t_of(12));
}

// A version 5 file: today's schema without what version 6 added.
void make_version_5(const std::string& path) {
  { ASSERT_NE(open_or_fail(path), nullptr); }
  RawDb raw(path);
  raw.exec("DROP TABLE sequence_gap; DROP TABLE sequence_track; PRAGMA user_version = 5;");
  // tool-1: 0-2, 6, 7 (3-5 missing), then a restart from 0 sampled later (no gap), then 3
  // (1-2 of the new run missing); tool-2: 0-1, nothing missing
  const auto row = [&](const char* tool, int sequence, long long t, long long logged) {
    raw.exec(
        "INSERT INTO attitude (tool_id, sequence, t_sample_ns, t_logged_ns, toolface_kind, "
        "qc, model) VALUES ('" +
        std::string(tool) + "', " + std::to_string(sequence) + ", " + std::to_string(t) + ", " +
        std::to_string(logged) + ", 0, 0, 'exact')");
  };
  for (int s : {0, 1, 2, 6, 7}) row("tool-1", s, s * 10, 1000 + s);
  row("tool-1", 0, 500, 2000);
  row("tool-1", 3, 530, 2003);
  row("tool-2", 0, 0, 3000);
  row("tool-2", 1, 10, 3001);
}

TEST_F(LogStoreTest, a_version_5_file_read_as_it_is_shows_the_gaps_of_its_rows) {
  make_version_5(path_);
  LogStoreConfig config;
  config.path = path_;
  config.read_only = true;
  auto store = LogStore::open(config);
  ASSERT_TRUE(store.ok()) << store.status().message();
  auto gaps = (*store)->sequence_gaps();
  ASSERT_TRUE(gaps.ok()) << gaps.status().message();
  ASSERT_EQ(gaps->size(), 2u);
  EXPECT_EQ((*gaps)[0].gap, (SequenceGap{3, 5, 20, 60, 1006}));
  EXPECT_EQ((*gaps)[1].gap, (SequenceGap{1, 2, 500, 530, 2003}));
}

TEST_F(LogStoreTest, migration_to_version_6_finds_the_gaps_of_older_rows_and_goes_on) {
  // GIVEN a version 5 file with gaps in its rows
  make_version_5(path_);
  // WHEN a writer opens it
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  // THEN it is at version 6, its gaps are in the table and the tracker goes on from its rows
  EXPECT_EQ(store->schema_version().value(), 6);
  EXPECT_EQ(store->gap_tracker().describe(), "tool-1:3-5,1-2");
  RawDb raw(path_);
  EXPECT_EQ(raw.rows("SELECT tool_id, first_missing, last_missing, t_detected_ns FROM "
                     "sequence_gap ORDER BY id"),
            (std::vector<std::vector<std::string>>{{"tool-1", "3", "5", "1006"},
                                                   {"tool-1", "1", "2", "2003"}}));
  EXPECT_EQ(raw.rows("SELECT tool_id, last_sequence, last_t_sample_ns FROM sequence_track "
                     "ORDER BY tool_id"),
            (std::vector<std::vector<std::string>>{{"tool-1", "3", "530"}, {"tool-2", "1", "10"}}));
  // AND new rows of the new run go on from its last sequence; a late one of it fills its gap
  messages::AttitudeMsg next = make_attitude("tool-1", 4, 540);
  messages::AttitudeMsg late = make_attitude("tool-1", 2, 520);
  ASSERT_TRUE(store->append({next, late}).ok());
  EXPECT_EQ(store->gap_tracker().describe(), "tool-1:3-5,1");
}

}  // namespace
}  // namespace mwd::log_store
