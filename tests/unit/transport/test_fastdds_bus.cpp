// Two or three Fast DDS buses in one process on a private domain, over UDP on 127.0.0.1 (the
// test loopback profile, intraprocess delivery off): every topic, durability, profile choice,
// and the lifetime rules of subscriptions.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include <vector>

#include "bus_test_support.hpp"
#include "fastdds_test_bus.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "test_messages.hpp"

namespace mwd::transport {
namespace {

using test::Inbox;
using test::key_of;

constexpr int kTestDomain = 57;

class FastDdsBusTest : public ::testing::Test {
 protected:
  static std::unique_ptr<MessageBus> make_bus(const std::string& name,
                                              FastDdsBusConfig config = {}) {
    return test::make_test_fastdds_bus(kTestDomain, name, std::move(config));
  }
};

template <typename Msg>
using MakeFn = Msg (*)(const std::string&, std::uint64_t);

// Writes one message for each of 100 keys after matching (more tools than Fast DDS's default
// 10 instances), and expects each to arrive once, intact, with plausible timestamps.
template <typename Msg>
void expect_topic_delivers(MessageBus& from, MessageBus& to, MakeFn<Msg> make) {
  const std::string prefix = "every-topic/";
  Inbox<Msg> inbox(prefix);
  auto subscription = to.subscribe<Msg>(inbox.handler());
  ASSERT_TRUE(subscription.ok()) << subscription.status().message();
  auto writer = from.writer<Msg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE(test::write_until_matched(**writer, inbox, make(prefix + "probe", 0)));

  const std::int64_t before_ns = runtime::wall_clock_ns();
  constexpr std::uint64_t kKeys = 100;
  std::vector<std::string> keys;
  for (std::uint64_t n = 1; n <= kKeys; ++n) keys.push_back(prefix + "T" + std::to_string(n));
  for (std::uint64_t n = 1; n <= kKeys; ++n) {
    ASSERT_TRUE((*writer)->write(make(keys[n - 1], n)).ok());
  }
  const std::int64_t after_write_ns = runtime::wall_clock_ns();
  ASSERT_TRUE(inbox.wait_until([&](const auto& all) {
    for (const auto& key : keys) {
      if (Inbox<Msg>::count_key(all, key) == 0) return false;
    }
    return true;
  }));
  const std::int64_t after_receive_ns = runtime::wall_clock_ns();

  const auto all = inbox.all();
  for (std::uint64_t n = 1; n <= kKeys; ++n) {
    SCOPED_TRACE(keys[n - 1]);
    EXPECT_EQ(Inbox<Msg>::count_key(all, keys[n - 1]), 1U);
    for (const auto& r : all) {
      if (key_of(r.message) != keys[n - 1]) continue;
      test::expect_same(make(keys[n - 1], n), r.message);
      // Same host, same clock: written within the writes, received after, before now.
      EXPECT_GE(r.info.source_timestamp_ns, before_ns);
      EXPECT_LE(r.info.source_timestamp_ns, after_write_ns);
      EXPECT_GE(r.info.reception_timestamp_ns, r.info.source_timestamp_ns);
      EXPECT_LE(r.info.reception_timestamp_ns, after_receive_ns);
    }
  }
}

TEST_F(FastDdsBusTest, delivers_every_topic_between_two_buses_with_values_intact) {
  // GIVEN two buses on the test domain
  auto a = make_bus("test-writer");
  auto b = make_bus("test-reader");
  ASSERT_TRUE(a && b);
  // WHEN each topic carries messages of 100 tools  THEN each arrives once, field for field
  {
    SCOPED_TRACE("raw samples");
    expect_topic_delivers<RawSampleMsg>(*a, *b, &test::make_raw_sample);
  }
  {
    SCOPED_TRACE("attitude");
    expect_topic_delivers<AttitudeMsg>(*a, *b, &test::make_attitude);
  }
  {
    SCOPED_TRACE("calibration");
    expect_topic_delivers<MagCalibrationMsg>(*a, *b, &test::make_calibration);
  }
  {
    SCOPED_TRACE("survey stations");
    expect_topic_delivers<SurveyStationMsg>(*a, *b, &test::make_survey_station);
  }
  {
    SCOPED_TRACE("health");
    expect_topic_delivers<ServiceHealthMsg>(*a, *b, &test::make_health);
  }
}

TEST_F(FastDdsBusTest, late_subscriber_gets_latest_calibration_of_each_tool) {
  // GIVEN calibrations written while nobody listens: two for X (the second replaces the
  // first), one for Y
  auto a = make_bus("test-calibrator");
  ASSERT_TRUE(a);
  auto writer = a->writer<transport::MagCalibrationMsg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  const std::string x = "late-cal/X";
  const std::string y = "late-cal/Y";
  ASSERT_TRUE((*writer)->write(test::make_calibration(x, 1)).ok());
  ASSERT_TRUE((*writer)->write(test::make_calibration(x, 2)).ok());
  ASSERT_TRUE((*writer)->write(test::make_calibration(y, 3)).ok());

  // WHEN a solver's bus starts later and subscribes
  auto b = make_bus("test-late-solver");
  ASSERT_TRUE(b);
  Inbox<MagCalibrationMsg> inbox("late-cal/");
  auto subscription = b->subscribe<transport::MagCalibrationMsg>(inbox.handler());
  ASSERT_TRUE(subscription.ok()) << subscription.status().message();

  // THEN it gets the latest calibration of each tool, once
  ASSERT_TRUE(inbox.wait_until([&](const auto& all) {
    return Inbox<MagCalibrationMsg>::count_key(all, x) > 0 &&
           Inbox<MagCalibrationMsg>::count_key(all, y) > 0;
  }));
  const auto all = inbox.all();
  EXPECT_EQ(all.size(), 2U);
  for (const auto& r : all) {
    test::expect_same(
        r.message.tool_id == x ? test::make_calibration(x, 2) : test::make_calibration(y, 3),
        r.message);
  }
}

TEST_F(FastDdsBusTest, latest_attitude_reader_gets_history_and_default_reader_only_live_data) {
  // GIVEN a solver that published attitudes of two tools before anyone listened
  auto solver = make_bus("test-solver");
  ASSERT_TRUE(solver);
  auto writer = solver->writer<transport::AttitudeMsg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  const std::string a = "history/A";
  const std::string b = "history/B";
  for (std::uint64_t n = 1; n <= 5; ++n)
    ASSERT_TRUE((*writer)->write(test::make_attitude(a, n)).ok());
  for (std::uint64_t n = 1; n <= 3; ++n)
    ASSERT_TRUE((*writer)->write(test::make_attitude(b, n)).ok());

  // WHEN a gateway joins with the ".latest" reader and a monitor with the default reader
  FastDdsBusConfig latest;
  latest.reader_profiles[kAttitudeTopic] = "mwd/attitude.latest.reader";
  auto gateway = make_bus("test-gateway", latest);
  auto monitor = make_bus("test-monitor");
  ASSERT_TRUE(gateway && monitor);
  Inbox<AttitudeMsg> gateway_inbox("history/");
  Inbox<AttitudeMsg> monitor_inbox("history/");
  auto gateway_sub = gateway->subscribe<transport::AttitudeMsg>(gateway_inbox.handler());
  auto monitor_sub = monitor->subscribe<transport::AttitudeMsg>(monitor_inbox.handler());
  ASSERT_TRUE(gateway_sub.ok()) << gateway_sub.status().message();
  ASSERT_TRUE(monitor_sub.ok()) << monitor_sub.status().message();

  // THEN the gateway's last delivery of each tool is that tool's latest solution
  auto last_sequence = [](const auto& all, const std::string& key) {
    std::uint64_t last = 0;
    for (const auto& r : all) {
      if (r.message.tool_id == key) last = r.message.sequence;
    }
    return last;
  };
  ASSERT_TRUE(gateway_inbox.wait_until(
      [&](const auto& all) { return last_sequence(all, a) == 5 && last_sequence(all, b) == 3; }));
  // AND the monitor, once it provably receives (a live probe), got none of the history
  ASSERT_TRUE(
      test::write_until_matched(**writer, monitor_inbox, test::make_attitude("history/probe", 0)));
  const auto seen = monitor_inbox.all();
  EXPECT_EQ(Inbox<AttitudeMsg>::count_key(seen, a), 0U);
  EXPECT_EQ(Inbox<AttitudeMsg>::count_key(seen, b), 0U);
}

TEST_F(FastDdsBusTest, missing_endpoint_profile_fails_that_endpoint_only) {
  // GIVEN a bus whose attitude reader profile does not exist
  FastDdsBusConfig config;
  config.reader_profiles[kAttitudeTopic] = "mwd/attitude.no_such.reader";
  auto bus = make_bus("test-bad-profile", config);
  ASSERT_TRUE(bus);
  // WHEN subscribing to attitude  THEN it fails naming the profile
  auto attitude =
      bus->subscribe<transport::AttitudeMsg>([](const AttitudeMsg&, const ReceiveInfo&) {});
  ASSERT_FALSE(attitude.ok());
  EXPECT_EQ(attitude.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(attitude.status().message().find("mwd/attitude.no_such.reader"), std::string::npos)
      << attitude.status().message();
  // AND the other endpoints still work
  EXPECT_TRUE(
      bus->subscribe<transport::RawSampleMsg>([](const RawSampleMsg&, const ReceiveInfo&) {}).ok());
  EXPECT_TRUE(bus->writer<transport::AttitudeMsg>().ok());
}

TEST_F(FastDdsBusTest, destroying_subscription_waits_for_running_handler_then_stops_deliveries) {
  auto a = make_bus("test-acquisition");
  auto b = make_bus("test-consumer");
  ASSERT_TRUE(a && b);
  auto writer = a->writer<transport::RawSampleMsg>();
  ASSERT_TRUE(writer.ok());

  // GIVEN a subscription whose handler blocks on one message until released, and a second
  // subscription that watches the same topic
  const std::string block_key = "stop/block";
  std::mutex mutex;
  std::condition_variable cv;
  bool entered = false;
  bool release = false;
  std::atomic<bool> handler_done{false};
  std::atomic<bool> destroyed{false};
  std::atomic<int> delivered_after_destroy{0};
  Inbox<RawSampleMsg> first_inbox("stop/");
  auto record = first_inbox.handler();
  auto first =
      b->subscribe<transport::RawSampleMsg>([&](const RawSampleMsg& m, const ReceiveInfo& info) {
        if (destroyed.load()) ++delivered_after_destroy;
        record(m, info);
        if (m.tool_id != block_key) return;
        std::unique_lock<std::mutex> lock(mutex);
        entered = true;
        cv.notify_all();
        cv.wait_for(lock, test::kTimeout, [&] { return release; });
        handler_done = true;
      });
  ASSERT_TRUE(first.ok());
  Inbox<RawSampleMsg> second_inbox("stop/");
  auto second = b->subscribe<transport::RawSampleMsg>(second_inbox.handler());
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(
      test::write_until_matched(**writer, first_inbox, test::make_raw_sample("stop/probe-1", 0)));
  ASSERT_TRUE(
      test::write_until_matched(**writer, second_inbox, test::make_raw_sample("stop/probe-2", 0)));

  // WHEN the handler is running and another thread destroys the subscription
  ASSERT_TRUE((*writer)->write(test::make_raw_sample(block_key, 1)).ok());
  {
    std::unique_lock<std::mutex> lock(mutex);
    ASSERT_TRUE(cv.wait_for(lock, test::kTimeout, [&] { return entered; }));
  }
  std::atomic<bool> destroying{false};
  bool handler_done_when_destroyed = false;
  std::thread destroyer([&] {
    destroying = true;
    first.value().reset();
    handler_done_when_destroyed = handler_done.load();
    destroyed = true;
  });
  while (!destroying.load()) std::this_thread::yield();
  // Give the destructor a moment to reach its wait; the assertion below does not depend on it.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(destroyed.load()) << "the destructor returned while a handler ran";
  {
    const std::lock_guard<std::mutex> lock(mutex);
    release = true;
    cv.notify_all();
  }
  destroyer.join();

  // THEN the destructor returned only after the handler
  EXPECT_TRUE(handler_done_when_destroyed);
  // AND later messages reach the surviving subscription but never the destroyed one
  for (std::uint64_t n = 1; n <= 5; ++n) {
    ASSERT_TRUE((*writer)->write(test::make_raw_sample("stop/after", n)).ok());
  }
  ASSERT_TRUE(second_inbox.wait_until(
      [](const auto& all) { return Inbox<RawSampleMsg>::count_key(all, "stop/after") == 5; }));
  EXPECT_EQ(delivered_after_destroy.load(), 0);
  EXPECT_EQ(Inbox<RawSampleMsg>::count_key(first_inbox.all(), "stop/after"), 0U);
}

TEST_F(FastDdsBusTest, endpoints_keep_working_after_their_bus_objects_are_gone) {
  // GIVEN a writer and a subscription whose bus objects are destroyed first
  auto a = make_bus("test-short-lived-writer");
  auto b = make_bus("test-short-lived-reader");
  ASSERT_TRUE(a && b);
  auto writer = a->writer<transport::ServiceHealthMsg>();
  Inbox<ServiceHealthMsg> inbox("orphan/");
  auto subscription = b->subscribe<transport::ServiceHealthMsg>(inbox.handler());
  ASSERT_TRUE(writer.ok() && subscription.ok());
  a.reset();
  b.reset();
  // WHEN the writer writes  THEN the subscription still receives
  EXPECT_TRUE(test::write_until_matched(**writer, inbox, test::make_health("orphan/svc", 1)));
  // (and destroying the endpoints afterwards tears the participants down cleanly)
}

}  // namespace
}  // namespace mwd::transport
