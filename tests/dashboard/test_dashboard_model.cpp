// The page's model without a bus or a socket: decimation to the newest attitude per tool,
// station lists through minimum curvature with refused stations marked, and ages.
#include <gtest/gtest.h>

#include <cmath>

#include "dashboard_config.hpp"
#include "dashboard_model.hpp"
#include "mwd/core/qc_flags.hpp"
#include "send_queue.hpp"

namespace mwd::dashboard {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

transport::AttitudeMsg attitude(const std::string& tool, std::uint64_t seq, double inc,
                                double azi_true) {
  transport::AttitudeMsg a;
  a.tool_id = tool;
  a.sequence = seq;
  a.inclination_deg = inc;
  a.azimuth_magnetic_deg = azi_true - 1.0;
  a.azimuth_true_deg = azi_true;
  a.toolface_deg = 45.0;
  return a;
}

transport::SurveyStationMsg station(double md, double inc, double azi, std::int64_t t) {
  transport::SurveyStationMsg s;
  s.tool_id = "tool-1";
  s.t_first_ns = t;
  s.t_last_ns = t + 1;
  s.attitude = attitude("tool-1", 0, inc, azi);
  s.measured_depth_m = md;
  return s;
}

TEST(DashboardModel, the_stream_carries_the_newest_attitude_of_each_tool_once) {
  // GIVEN three attitudes of tool-1 and one of tool-2 within one tick
  DashboardModel model({});
  model.on_attitude(attitude("tool-1", 1, 10.0, 100.0), 1);
  model.on_attitude(attitude("tool-1", 2, 11.0, 100.0), 2);
  model.on_attitude(attitude("tool-1", 3, 12.0, 100.0), 3);
  model.on_attitude(attitude("tool-2", 9, 50.0, 200.0), 4);
  // WHEN the tick takes them
  auto first = model.take_attitudes();
  auto second = model.take_attitudes();
  // THEN one item per tool, the newest, and nothing on the next tick
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ((*first)["items"].size(), 2u);
  EXPECT_EQ((*first)["items"][0]["tool"], "tool-1");
  EXPECT_EQ((*first)["items"][0]["seq"], 3);
  EXPECT_EQ((*first)["items"][0]["inc"], 12.0);
  EXPECT_EQ((*first)["items"][1]["seq"], 9);
  EXPECT_FALSE(second.has_value());
}

TEST(DashboardModel, the_azimuth_shown_is_the_configured_north) {
  // GIVEN a model showing magnetic azimuth
  ModelOptions options;
  options.north = core::survey::NorthKind::kMagnetic;
  DashboardModel model(options);
  model.on_attitude(attitude("tool-1", 1, 10.0, 100.0), 1);
  // WHEN the attitude is taken THEN its azimuth is the magnetic one
  EXPECT_EQ((*model.take_attitudes())["items"][0]["azi"], 99.0);
}

TEST(DashboardModel, stations_get_minimum_curvature_and_refused_ones_are_marked) {
  // GIVEN stations at 1000 m (30 deg, 90 deg), 1030 m (30 deg, 90 deg), one without depth,
  // one at 1030 m again and one that failed the field check
  DashboardModel model({});
  model.on_station(station(1000.0, 30.0, 90.0, 1 * kSecond), 0);
  model.on_station(station(1030.0, 30.0, 90.0, 2 * kSecond), 0);
  model.on_station(station(std::nan(""), 30.0, 90.0, 3 * kSecond), 0);
  model.on_station(station(1030.0, 31.0, 90.0, 4 * kSecond), 0);
  auto bad = station(1060.0, 30.0, 90.0, 5 * kSecond);
  bad.attitude.qc = core::kQcTotalFieldOutOfTolerance;
  model.on_station(bad, 0);
  // AND the first one again (a durable topic's history on reconnect)
  model.on_station(station(1000.0, 30.0, 90.0, 1 * kSecond), 0);
  // WHEN the changed lists are taken
  auto lists = model.take_station_lists();
  // THEN the list is in depth order; a straight 30 m at 30 deg east is 30 cos30 down, 30 sin30 east
  ASSERT_EQ(lists.size(), 1u);
  const auto& rows = lists[0]["rows"];
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_FALSE(rows[0]["excluded"]);
  EXPECT_DOUBLE_EQ(rows[0]["tvd"].get<double>(), 0.0);
  EXPECT_FALSE(rows[1]["excluded"]);
  EXPECT_NEAR(rows[1]["tvd"].get<double>(), 30.0 * std::cos(M_PI / 6), 1e-9);
  EXPECT_NEAR(rows[1]["e"].get<double>(), 30.0 * std::sin(M_PI / 6), 1e-9);
  EXPECT_NEAR(rows[1]["n"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(rows[1]["dls"].get<double>(), 0.0, 1e-9);
  EXPECT_TRUE(rows[2]["excluded"]);  // the second one at 1030 m: depth does not increase
  EXPECT_TRUE(rows[3]["excluded"]);
  EXPECT_EQ(rows[3]["reason"], "QC");
  EXPECT_TRUE(rows[4]["excluded"]);
  EXPECT_EQ(rows[4]["reason"], "no depth");
  EXPECT_TRUE(model.take_station_lists().empty());
}

TEST(DashboardModel, status_gives_the_age_of_each_tools_newest_attitude_and_of_health) {
  // GIVEN an attitude at t = 1 s and a health report at t = 2 s
  DashboardModel model({});
  model.on_attitude(attitude("tool-1", 1, 10.0, 100.0), 1 * kSecond);
  transport::ServiceHealthMsg health;
  health.service = "mwd-solver";
  health.samples_received = 42;
  model.on_health(health, 2 * kSecond);
  // WHEN the status is taken at t = 13 s
  const auto status = model.status(13 * kSecond);
  // THEN the attitude is 12 s old and the solver, silent for 11 s, is not alive
  EXPECT_DOUBLE_EQ(status["attitude_age_s"]["tool-1"].get<double>(), 12.0);
  ASSERT_EQ(status["health"].size(), 1u);
  EXPECT_EQ(status["health"][0]["received"], 42);
  EXPECT_FALSE(status["health"][0]["alive"]);
}

TEST(SendQueue, a_full_queue_drops_the_oldest_and_counts_it) {
  // GIVEN a queue of three
  SendQueue queue(3);
  // WHEN five messages are pushed
  for (int i = 0; i < 5; ++i) {
    queue.push({std::make_shared<const std::string>(std::to_string(i)), false});
  }
  // THEN the newest three are there and two were dropped
  EXPECT_EQ(queue.dropped(), 2u);
  EXPECT_EQ(*queue.pop().bytes, "2");
  EXPECT_EQ(*queue.pop().bytes, "3");
  EXPECT_EQ(*queue.pop().bytes, "4");
  EXPECT_TRUE(queue.empty());
}

TEST(DashboardConfig, listen_addresses_are_read_and_bad_ones_refused) {
  // GIVEN listen texts
  ServerOptions server;
  // THEN good ones set address and port, bad ones say why
  ASSERT_TRUE(parse_listen("0.0.0.0:9000", server).ok());
  EXPECT_EQ(server.address, "0.0.0.0");
  EXPECT_EQ(server.port, 9000);
  ASSERT_TRUE(parse_listen("[::1]:80", server).ok());
  EXPECT_EQ(server.address, "::1");
  EXPECT_FALSE(parse_listen("8080", server).ok());
  EXPECT_FALSE(parse_listen("host:", server).ok());
  EXPECT_FALSE(parse_listen("host:70000", server).ok());
  EXPECT_FALSE(parse_listen("host:80a", server).ok());
}

}  // namespace
}  // namespace mwd::dashboard
