// What mwd-replay decides before it publishes: channels replayed, filtered out or refused (and
// why), the log-time window, and pacing from absolute deadlines.
#include <gtest/gtest.h>

#include "mwd/recorder/replay_plan.hpp"

namespace mwd::recorder {
namespace {

mcap::FileInfo rig_file() {
  mcap::FileInfo info;
  info.schemas = {{1, "mwd::idl::RawSample", "omgidl", "idl"},
                  {2, "mwd::idl::MagCalibration", "omgidl", "idl"},
                  {3, "vendor::Thing", "omgidl", "idl"},
                  {4, "mwd::idl::Attitude", "ros2msg", "msg"}};
  info.channels = {
      {1, 1, "mwd/raw_sample", "cdr", {}},     {2, 2, "mwd/mag_calibration", "cdr", {}},
      {3, 3, "vendor/thing", "cdr", {}},       {4, 4, "mwd/attitude", "cdr", {}},
      {5, 1, "mwd/survey_station", "cdr", {}}, {6, 1, "mwd/raw_sample", "json", {}},
      {7, 0, "mwd/service_health", "cdr", {}}};
  info.start_time_ns = 1'000'000'000;
  info.end_time_ns = 11'000'000'000;
  return info;
}

class ReplayPlanTest : public ::testing::Test {};

TEST_F(ReplayPlanTest, replays_rig_channels_and_refuses_the_others_with_a_reason) {
  // GIVEN a file with rig channels and channels no replay can publish correctly
  // WHEN the channels are planned without a filter
  const auto plan = plan_channels(rig_file(), {});
  // THEN the rig's raw samples and calibrations are replayed, each other one refused
  ASSERT_EQ(plan.size(), 7u);
  using Kind = ChannelDecision::Kind;
  EXPECT_EQ(plan[0].kind, Kind::kReplay);
  EXPECT_EQ(plan[0].type_name, "mwd::idl::RawSample");
  EXPECT_EQ(plan[1].kind, Kind::kReplay);
  EXPECT_EQ(plan[2].kind, Kind::kRefused);
  EXPECT_NE(plan[2].reason.find("unknown schema 'vendor::Thing'"), std::string::npos)
      << plan[2].reason;
  EXPECT_EQ(plan[3].kind, Kind::kRefused);
  EXPECT_NE(plan[3].reason.find("not omgidl"), std::string::npos) << plan[3].reason;
  EXPECT_EQ(plan[4].kind, Kind::kRefused);  // a rig topic with another rig type
  EXPECT_NE(plan[4].reason.find("mwd::idl::SurveyStation"), std::string::npos) << plan[4].reason;
  EXPECT_EQ(plan[5].kind, Kind::kRefused);
  EXPECT_NE(plan[5].reason.find("'json' is not cdr"), std::string::npos) << plan[5].reason;
  EXPECT_EQ(plan[6].kind, Kind::kRefused);
  EXPECT_NE(plan[6].reason.find("has none"), std::string::npos) << plan[6].reason;
}

TEST_F(ReplayPlanTest, a_topic_filter_leaves_the_other_channels_out_without_refusing_them) {
  const auto plan = plan_channels(rig_file(), {"mwd/mag_calibration", "vendor/thing"});
  using Kind = ChannelDecision::Kind;
  EXPECT_EQ(plan[0].kind, Kind::kFilteredOut);
  EXPECT_EQ(plan[1].kind, Kind::kReplay);
  EXPECT_EQ(plan[2].kind, Kind::kRefused);
  EXPECT_EQ(plan[3].kind, Kind::kFilteredOut);
  EXPECT_EQ(unmatched_topics(rig_file(), {"mwd/raw_sample", "mwd/typo"}),
            (std::vector<std::string>{"mwd/typo"}));
}

TEST_F(ReplayPlanTest, the_window_starts_at_the_offset_and_lasts_the_duration) {
  const ReplayWindow all = replay_window(rig_file(), 0.0, 0.0);
  EXPECT_EQ(all.start_ns, 1'000'000'000u);
  EXPECT_EQ(all.end_ns, UINT64_MAX);
  const ReplayWindow part = replay_window(rig_file(), 2.5, 3.0);
  EXPECT_EQ(part.start_ns, 3'500'000'000u);
  EXPECT_EQ(part.end_ns, 6'500'000'000u);
}

TEST_F(ReplayPlanTest, deadlines_come_from_the_anchor_not_from_the_previous_send) {
  // GIVEN a pacer at 1x anchored at the first message
  Pacer pacer(1.0);
  EXPECT_EQ(pacer.deadline_ns(5'000, 100), 100);
  // WHEN the later messages are asked for late (the sender overslept)
  // THEN their deadlines stay where the recording puts them: no error builds up
  EXPECT_EQ(pacer.deadline_ns(15'000, 9'999'999), 10'100);
  EXPECT_EQ(pacer.deadline_ns(1'000'005'000, 5'000'000'000), 1'000'000'100);
  // AND a message logged before the anchor goes at once
  EXPECT_EQ(pacer.deadline_ns(4'000, 200), 100);
}

TEST_F(ReplayPlanTest, rate_two_halves_the_intervals_and_rate_zero_sends_at_once) {
  Pacer fast(2.0);
  EXPECT_EQ(fast.deadline_ns(0, 1'000), 1'000);
  EXPECT_EQ(fast.deadline_ns(1'000'000, 1'000), 501'000);
  Pacer slow(0.5);
  EXPECT_EQ(slow.deadline_ns(0, 0), 0);
  EXPECT_EQ(slow.deadline_ns(1'000, 0), 2'000);
  Pacer afap(0.0);
  EXPECT_EQ(afap.deadline_ns(0, 7), 7);
  EXPECT_EQ(afap.deadline_ns(1'000'000'000, 9), 9);
  // reset: the next pass anchors afresh
  fast.reset();
  EXPECT_EQ(fast.deadline_ns(1'000'000, 50), 50);
}

TEST_F(ReplayPlanTest, timing_stats_give_nearest_rank_quantiles) {
  TimingStats stats;
  EXPECT_EQ(stats.quantile_ns(0.5), 0);
  for (int i = 100; i >= 1; --i) stats.add(i * 1000);
  EXPECT_EQ(stats.count(), 100u);
  EXPECT_EQ(stats.quantile_ns(0.5), 50'000);
  EXPECT_EQ(stats.quantile_ns(0.99), 99'000);
  EXPECT_EQ(stats.max_ns(), 100'000);
  EXPECT_EQ(stats.quantile_ns(0.0), 1'000);
}

}  // namespace
}  // namespace mwd::recorder
