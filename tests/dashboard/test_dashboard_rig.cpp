// mwd-dashboard with the rig, all real processes: Foxglove's client library (Node) decodes the
// live attitude stream, Debian's Chromium renders the page, bad clients are refused, and the
// page says so when the acquisition is killed. The solver's values come from the log store.
#include <cmath>
#include <cstdio>
#include <regex>

#include <nlohmann/json.hpp>

#include "../integration/rig_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

std::string node_dir() {
  return MWD_DASHBOARD_NODE_DIR;
}

std::string one_decimal(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(json::parse(line));
  }
  return lines;
}

// Seven more tools, still: traffic enough that a client that stops reading fills its socket.
std::string extra_tools() {
  std::string yaml;
  for (int i = 2; i <= 8; ++i) {
    yaml += "  - id: tool-" + std::to_string(i) + R"(
    at_end: hold
    program:
      - {inclination_deg: 10, azimuth_deg: 20, toolface_deg: 30, hold_s: 1}
)";
  }
  return yaml;
}

class DashboardRigTest : public RigTest {
 protected:
  // Runs a Node script of tests/dashboard with its packages; its stdout, or a failure.
  std::string run_node(const std::string& label, std::vector<std::string> args,
                       std::chrono::seconds timeout = 90s) {
    std::vector<std::string> argv{MWD_NODE_EXECUTABLE};
    for (auto& a : args) argv.push_back(std::move(a));
    ChildProcess child(argv, path(label + ".out"), path(label + ".err"));
    const auto code = child.wait_for_exit(timeout);
    EXPECT_EQ(code, 0) << label << ": " << child.err();
    return child.out();
  }

  int dashboard_port(ChildProcess& dashboard) {
    static const std::regex kServing(R"(mwd-dashboard: http://127\.0\.0\.1:(\d+)/)");
    int port = -1;
    eventually(
        [&] {
          std::smatch match;
          const std::string out = dashboard.out();
          if (!std::regex_search(out, match, kServing)) return false;
          port = std::stoi(match[1].str());
          return true;
        },
        20s);
    return port;
  }

  std::vector<log_store::StoredAttitude> logged_attitudes() const {
    auto store = open_log("log.sqlite");
    if (!store) return {};
    log_store::LogStore::Query query;
    query.tool_id = "tool-1";
    auto rows = store->query(query);
    return rows.ok() ? rows.value() : std::vector<log_store::StoredAttitude>{};
  }
  std::vector<log_store::StoredSurveyStation> logged_stations() const {
    if (!std::filesystem::exists(path("log.sqlite"))) return {};
    auto store = open_log("log.sqlite");
    if (!store) return {};
    log_store::LogStore::Query query;
    query.tool_id = "tool-1";
    auto rows = store->query_survey_stations(query);
    return rows.ok() ? rows.value() : std::vector<log_store::StoredSurveyStation>{};
  }
};

void expect_same_attitude(const json& decoded, const messages::AttitudeMsg& solver,
                          const std::string& encoding) {
  SCOPED_TRACE(encoding + " seq " + std::to_string(solver.sequence));
  const auto same = [&](const char* field, double expected) {
    if (std::isnan(expected)) {
      EXPECT_TRUE(decoded[field].is_null() ||
                  (decoded[field].is_number() && std::isnan(decoded[field].get<double>())))
          << field;
    } else {
      ASSERT_TRUE(decoded[field].is_number()) << field << ": " << decoded.dump();
      EXPECT_EQ(decoded[field].get<double>(), expected) << field;
    }
  };
  EXPECT_EQ(decoded["tool_id"], solver.tool_id);
  same("inclination_deg", solver.inclination_deg);
  same("azimuth_magnetic_deg", solver.azimuth_magnetic_deg);
  same("azimuth_true_deg", solver.azimuth_true_deg);
  same("toolface_deg", solver.toolface_deg);
  same("gravity_toolface_deg", solver.gravity_toolface_deg);
  same("magnetic_toolface_deg", solver.magnetic_toolface_deg);
  same("total_field_nT", solver.total_field_nT);
  same("dip_deg", solver.dip_deg);
  EXPECT_EQ(decoded["toolface_kind"].get<int>(), solver.toolface_kind);
  EXPECT_EQ(decoded["qc"].get<std::uint32_t>(), solver.qc);
  EXPECT_EQ(decoded["model"], solver.model);
  EXPECT_EQ(decoded["reference_source"], solver.reference_source);
}

TEST_F(DashboardRigTest,
       foxglove_and_chromium_show_the_solvers_values_and_bad_clients_are_refused) {
  // GIVEN the rig (tool still at 30 deg, then built to 40 deg and still again; the bit held at
  // 1000 m, so the second station has no new depth) and the dashboard on a free port
  write_file("scenario.yaml", noise_free_scenario(R"(  - id: tool-1
    at_end: hold
    program:
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: 3}
      - {inclination_deg: 40, azimuth_deg: 95, toolface_deg: 247.3, ramp_s: 3, hold_s: 3}
)" + extra_tools(),
                                                  100.0));
  write_file("solver.yaml", "survey: {sensor_offset_m: 15}\n");
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& depth = start("depth", "mwd-rig-depth", {"--set", "1000"});
  auto& gateway = start("gateway", "mwd-gateway",
                        {"--device", line.device(), "--log-store", path("log.sqlite")});
  auto& solver = start("solver", "mwd-solver",
                       {"--config", path("solver.yaml"), "--ref-field-nt", "50000", "--ref-dip-deg",
                        "60", "--declination-deg", "0", "--health-interval-ms", "500"});
  auto& dashboard = start("dashboard", "mwd-dashboard",
                          {"--listen", "127.0.0.1:0", "--stall-timeout-s", "2",
                           "--client-buffer-bytes", "16384", "--max-clients", "40"});
  const int port = dashboard_port(dashboard);
  ASSERT_GT(port, 0) << dashboard.err();
  const std::string host_port = "127.0.0.1:" + std::to_string(port);
  std::this_thread::sleep_for(1500ms);
  auto& acquisition = start("acquisition", "mwd-acquisition",
                            {"--scenario", path("scenario.yaml"), "--wait-for-readers-s", "10"});
  ASSERT_TRUE(eventually([&] { return logged_stations().size() >= 2; }, 40s, 200ms))
      << solver.err() << gateway.err();

  // WHEN Foxglove's client library subscribes the attitude channels
  const auto lines =
      json_lines(run_node("foxglove", {node_dir() + "/foxglove_attitudes.mjs",
                                       "ws://" + host_port + "/foxglove", "20", "tool-1"}));
  // THEN every rig topic is advertised as cdr and json, and each decoded attitude is the solver's
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0]["server"], "mwd-dashboard");
  EXPECT_EQ(lines[0]["channels"],
            json::array({"mwd/attitude cdr", "mwd/attitude json", "mwd/mag_calibration cdr",
                         "mwd/mag_calibration json", "mwd/raw_sample cdr", "mwd/raw_sample json",
                         "mwd/rig_depth cdr", "mwd/rig_depth json", "mwd/service_health cdr",
                         "mwd/service_health json", "mwd/survey_station cdr",
                         "mwd/survey_station json"}));
  std::map<std::uint64_t, messages::AttitudeMsg> by_seq;
  ASSERT_TRUE(eventually(
      [&] {
        by_seq.clear();
        for (const auto& row : logged_attitudes()) by_seq[row.attitude.sequence] = row.attitude;
        for (std::size_t i = 1; i < lines.size(); ++i) {
          if (by_seq.count(lines[i]["attitude"]["seq"].get<std::uint64_t>()) == 0) return false;
        }
        return true;
      },
      10s, 200ms));
  int decoded[2] = {0, 0};
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const json& a = lines[i]["attitude"];
    const std::string encoding = lines[i]["encoding"];
    expect_same_attitude(a, by_seq.at(a["seq"].get<std::uint64_t>()), encoding);
    ++decoded[encoding == "cdr" ? 0 : 1];
  }
  EXPECT_EQ(decoded[0], 20);
  EXPECT_EQ(decoded[1], 20);

  // WHEN headless Chromium loads the page
  const auto page = json::parse(run_node(
      "page", {node_dir() + "/page_check.mjs", "http://" + host_port + "/", "live", path("page")}));
  // THEN it shows the solver's newest inclination, azimuth (true) and toolface to 0.1 deg
  const auto attitudes = logged_attitudes();
  ASSERT_FALSE(attitudes.empty());
  const messages::AttitudeMsg& newest = attitudes.back().attitude;
  EXPECT_EQ(page["inc"], one_decimal(newest.inclination_deg));
  EXPECT_EQ(page["azi"], one_decimal(newest.azimuth_true_deg));
  EXPECT_EQ(page["tf"], one_decimal(newest.toolface_deg));
  EXPECT_EQ(page["inc"], "40.0");
  EXPECT_EQ(page["tf"], "247.3");
  EXPECT_EQ(page["tf_kind"], "gravity (GTF)");
  EXPECT_EQ(page["azi_north"], "true");
  EXPECT_EQ(page["depth"], "1000.00");
  EXPECT_EQ(page["tools"], json::array({"tool-1", "tool-2", "tool-3", "tool-4", "tool-5", "tool-6",
                                        "tool-7", "tool-8"}));
  // AND the station list: the first at the sensor's depth, the second (no new depth) struck through
  const auto stations = logged_stations();
  ASSERT_GE(page["stations"].size(), 2u);
  const auto& first = page["stations"][0];
  EXPECT_EQ(first["cells"][0], "985.00");
  char inc_text[32];
  std::snprintf(inc_text, sizeof inc_text, "%.2f", stations[0].station.attitude.inclination_deg);
  EXPECT_EQ(first["cells"][1], inc_text);
  EXPECT_EQ(first["cells"][3], "0.00");  // the first station is the trajectory's origin
  EXPECT_FALSE(first["excluded"]);
  EXPECT_FALSE(first["struck"]);
  const auto& second = page["stations"][1];
  EXPECT_EQ(second["cells"][0], "985.00");
  EXPECT_TRUE(second["excluded"]);
  EXPECT_TRUE(second["struck"]);
  // AND each service's health, the solver alive with its counters
  bool solver_alive = false;
  for (const auto& row : page["health"]) {
    if (row[0].get<std::string>().rfind("mwd-solver", 0) == 0) solver_alive = row[1] == "alive";
  }
  EXPECT_TRUE(solver_alive) << page["health"].dump();

  // WHEN a Foxglove client stops reading the busiest channel while another keeps reading
  const auto slow =
      json::parse(run_node("slow", {node_dir() + "/slow_client.mjs", host_port, "30"}));
  // THEN the stalled one is dropped and the other one goes on receiving
  ASSERT_TRUE(slow["stalled_dropped"]) << slow.dump();
  EXPECT_TRUE(slow["stalled_closed"]) << slow.dump();
  EXPECT_TRUE(slow["reader_open"]);
  EXPECT_GT(slow["reader_messages_after_drop"].get<int>(), 100) << slow.dump();
  EXPECT_EQ(slow["stats"]["clients_dropped"], 1);
  EXPECT_GT(slow["stats"]["messages_dropped"].get<int>(), 0);  // the oldest went first

  // WHEN clients send bad input
  const auto bad = json::parse(run_node("bad", {node_dir() + "/bad_input.mjs", host_port}));
  // THEN each is refused with a reason, and the service goes on serving
  EXPECT_EQ(bad["malformed"]["level"], 2);
  EXPECT_EQ(bad["malformed"]["message"], "refused: not JSON");
  EXPECT_EQ(bad["unknown_channel"]["level"], 2);
  EXPECT_EQ(bad["unknown_channel"]["message"], "unknown channel id 999");
  EXPECT_EQ(bad["bad_field"]["message"], "refused: \"id\" must be an unsigned 32-bit integer");
  EXPECT_TRUE(bad["still_open_after_bad_messages"]);
  // The server sends close 1009 and ends the connection; a client still writing its frame may
  // see the reset (1006) before it reads that close.
  EXPECT_TRUE(bad["big_frame"]["code"] == 1009 || bad["big_frame"]["code"] == 1006) << bad.dump();
  EXPECT_EQ(bad["connections"]["opened"], 40);
  EXPECT_EQ(bad["connections"]["refused_503"], 460);
  EXPECT_EQ(bad["connections"]["other"], json::array());
  EXPECT_EQ(bad["after"], "serverInfo");
  EXPECT_EQ(bad["stats"]["malformed_messages"], 2);
  EXPECT_EQ(bad["stats"]["unknown_channels"], 1);
  EXPECT_EQ(bad["stats"]["oversize_messages"], 1);
  EXPECT_TRUE(dashboard.running());

  // WHEN the acquisition is killed
  acquisition.send(SIGKILL);
  ASSERT_TRUE(acquisition.wait_for_exit(5s).has_value());
  // THEN the page says the attitude stopped coming
  const auto stale = json::parse(
      run_node("stale", {node_dir() + "/page_check.mjs", "http://" + host_port + "/", "stale"}));
  EXPECT_TRUE(std::regex_match(stale["stale"].get<std::string>(),
                               std::regex(R"(no attitude for ([3-9]|[1-9]\d+) s)")))
      << stale["stale"];
  EXPECT_EQ(stale["inc"], "40.0");  // the last value stays, marked stale

  EXPECT_EQ(dashboard.stop(), 0) << dashboard.err();
  EXPECT_EQ(solver.stop(), 0);
  EXPECT_EQ(gateway.stop(), 0);
  EXPECT_EQ(depth.stop(), 0);
}

}  // namespace
}  // namespace mwd::test
