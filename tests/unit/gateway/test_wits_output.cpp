// The gateway's WITS level 0 output: what it sends for attitudes and survey stations, its
// heartbeat, the item map from the config, and the two sinks on real endpoints (a loopback TCP
// client, a pty). Records are read back by a decoder written here from the format.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include <spdlog/sinks/null_sink.h>

#include "mwd/gateway/gateway_config.hpp"
#include "mwd/gateway/wits_output.hpp"
#include "mwd/test/wits_decoder.hpp"

namespace mwd::gateway {
namespace {

using namespace std::chrono_literals;
using Record = std::map<std::string, std::string>;

std::vector<Record> decode(const std::string& stream) {
  return test::decode_wits(stream);
}

class FakeSink final : public WitsSink {
 public:
  core::Status send(const std::string& record) override {
    const std::lock_guard<std::mutex> lock(mutex);
    bytes += record;
    return {};
  }
  std::string describe() const override { return "fake"; }
  std::vector<Record> records() {
    const std::lock_guard<std::mutex> lock(mutex);
    return decode(bytes);
  }
  std::mutex mutex;
  std::string bytes;
};

std::shared_ptr<spdlog::logger> quiet() {
  return std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout = 5s) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < give_up) {
    if (condition()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return condition();
}

transport::AttitudeMsg attitude(const std::string& tool, double toolface, std::uint8_t kind) {
  transport::AttitudeMsg a;
  a.tool_id = tool;
  a.inclination_deg = 30.0;
  a.toolface_deg = toolface;
  a.toolface_kind = kind;
  return a;
}

class WitsOutputTest : public ::testing::Test {
 protected:
  void make(WitsConfig config = {}) {
    auto sink = std::make_unique<FakeSink>();
    sink_ = sink.get();
    config.enabled = true;
    output_ = std::make_unique<WitsOutput>(config, "tool-1", std::move(sink), quiet());
    output_->start();
  }
  FakeSink* sink_ = nullptr;
  std::unique_ptr<WitsOutput> output_;
};

TEST_F(WitsOutputTest, sends_a_heartbeat_at_once_and_then_every_interval) {
  WitsConfig config;
  config.heartbeat_interval = 50ms;
  config.well_id = "W-7";
  make(config);
  ASSERT_TRUE(eventually([&] { return sink_->records().size() >= 3; }));
  for (const Record& r : sink_->records()) EXPECT_EQ(r, (Record{{"0101", "W-7"}}));
}

TEST_F(WitsOutputTest, live_toolface_of_the_line_tool_is_sent_by_kind_at_most_every_interval) {
  WitsConfig config;
  config.live_interval = 1h;  // only the first of a burst may go
  make(config);
  output_->on_attitude(attitude("tool-2", 99.0, 0));  // not the line's tool
  output_->on_attitude(attitude("tool-1", 132.1, 0));
  output_->on_attitude(attitude("tool-1", 140.0, 0));  // within the interval: not sent
  ASSERT_TRUE(eventually([&] { return output_->stats().live_records == 1; }));
  std::this_thread::sleep_for(50ms);
  std::vector<Record> live;
  for (const Record& r : sink_->records()) {
    if (!r.count("0101")) live.push_back(r);
  }
  ASSERT_EQ(live.size(), 1u);
  EXPECT_EQ(live[0], (Record{{"0717", "132.10"}}));
}

TEST_F(WitsOutputTest, magnetic_toolface_goes_to_its_own_item) {
  WitsConfig config;
  config.live_interval = 0ms;
  make(config);
  output_->on_attitude(attitude("tool-1", 221.5, 1));
  ASSERT_TRUE(eventually([&] { return output_->stats().live_records == 1; }));
  bool found = false;
  for (const Record& r : sink_->records()) found = found || r == Record{{"0716", "221.50"}};
  EXPECT_TRUE(found);
}

TEST_F(WitsOutputTest, every_survey_station_gives_a_record_7_in_order) {
  make();
  for (int i = 0; i < 5; ++i) {
    transport::SurveyStationMsg s;
    s.tool_id = "tool-1";
    s.attitude.inclination_deg = 10.0 + i;
    s.attitude.azimuth_magnetic_deg = 100.0;
    s.attitude.azimuth_true_deg = 104.0;  // declination set: the corrected azimuth is true
    s.attitude.gravity_toolface_deg = 45.0;
    s.attitude.magnetic_toolface_deg = 149.0;
    output_->on_survey_station(s);
  }
  ASSERT_TRUE(eventually([&] { return output_->stats().survey_records == 5; }));
  std::vector<Record> surveys;
  for (const Record& r : sink_->records()) {
    if (r.count("0713")) surveys.push_back(r);
  }
  ASSERT_EQ(surveys.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(surveys[i].at("0713"), std::to_string(10 + i) + ".00");
    EXPECT_EQ(surveys[i].at("0715"), "104.00");
    EXPECT_EQ(surveys[i].at("0716"), "149.00");
    EXPECT_EQ(surveys[i].at("0717"), "45.00");
    EXPECT_EQ(surveys[i].count("0708"), 0u);  // no measured depth known: not sent
  }
}

TEST_F(WitsOutputTest, config_maps_items_and_refuses_bad_values) {
  GatewayAppConfig config;
  const auto ok = read_gateway_config(
      YAML::Load("wits: {enabled: true, tcp_port: 0, heartbeat_interval_ms: 10000, "
                 "items: {live_gravity_toolface: 722, survey_north: 0}}"),
      config, "test.yaml");
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_TRUE(config.wits.enabled);
  EXPECT_EQ(wits::item_id_text(*config.wits.items.live_gravity_toolface), "0722");
  EXPECT_FALSE(config.wits.items.survey_north.has_value());
  for (const char* bad :
       {"wits: {heartbeat_interval_ms: 31000}", "wits: {items: {survey_nort: 718}}",
        "wits: {items: {heartbeat: 0}}", "wits: {items: {survey_east: 7000}}",
        "wits: {enabled: true}", "wits: {decimals: 12}"}) {
    GatewayAppConfig c;
    const auto st = read_gateway_config(YAML::Load(bad), c, "test.yaml");
    EXPECT_FALSE(st.ok()) << bad;
    EXPECT_NE(st.message().find("wits"), std::string::npos) << st.message();
  }
}

TEST(TcpWitsServerTest, every_connected_client_gets_whole_records) {
  auto server = TcpWitsServer::open("127.0.0.1", 0);
  ASSERT_TRUE(server.ok()) << server.status().message();
  EXPECT_EQ(server.value()->send("&&\r\n0101X\r\n!!\r\n").code(), core::StatusCode::kIoError);
  // GIVEN two clients on loopback
  std::vector<int> clients;
  for (int i = 0; i < 2; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(server.value()->port());
    inet_pton(AF_INET, "127.0.0.1", &address.sin_addr);
    ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    clients.push_back(fd);
  }
  ASSERT_TRUE(eventually([&] { return server.value()->stats().clients_accepted == 2; }));
  // WHEN a record goes out, THEN both read it whole
  ASSERT_TRUE(server.value()->send("&&\r\n071330.00\r\n!!\r\n").ok());
  for (int fd : clients) {
    std::string got;
    char buffer[256];
    while (got.find("!!\r\n") == std::string::npos) {
      pollfd p{fd, POLLIN, 0};
      ASSERT_GT(poll(&p, 1, 5000), 0);
      const ssize_t n = read(fd, buffer, sizeof buffer);
      ASSERT_GT(n, 0);
      got.append(buffer, static_cast<std::size_t>(n));
    }
    EXPECT_EQ(decode(got), (std::vector<Record>{{{"0713", "30.00"}}}));
  }
  // AND a client that left is dropped, the other still served
  close(clients[0]);
  for (int i = 0; i < 3; ++i) (void)server.value()->send("&&\r\n0101X\r\n!!\r\n");
  EXPECT_EQ(server.value()->stats().clients_dropped, 1u);
  EXPECT_EQ(server.value()->stats().clients_connected, 1u);
  close(clients[1]);
}

TEST(SerialWitsSinkTest, writes_records_to_a_second_serial_line) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  serial::SerialPortConfig line;
  line.device = name;
  auto sink = SerialWitsSink::open(line);
  ASSERT_TRUE(sink.ok()) << sink.status().message();
  ASSERT_TRUE(sink.value()->send("&&\r\n071330.00\r\n!!\r\n").ok());
  std::string got;
  char buffer[256];
  while (got.find("!!\r\n") == std::string::npos) {
    pollfd p{master, POLLIN, 0};
    ASSERT_GT(poll(&p, 1, 5000), 0);
    const ssize_t n = read(master, buffer, sizeof buffer);
    ASSERT_GT(n, 0);
    got.append(buffer, static_cast<std::size_t>(n));
  }
  EXPECT_EQ(decode(got), (std::vector<Record>{{{"0713", "30.00"}}}));
  close(slave);
  close(master);
}

}  // namespace
}  // namespace mwd::gateway
