// The example configs in deploy/config/: each one reads with its service's own reader, and a
// file whose header says "mwd-config: defaults" holds exactly the built-in defaults (field by
// field, but the keys it names after "except").
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "mwd/acquisition/service_config.hpp"
#include "mwd/can/can_link_config.hpp"
#include "mwd/can/node_map.hpp"
#include "mwd/gateway/gateway_config.hpp"
#include "mwd/runtime/yaml_config.hpp"
#ifdef MWD_HAVE_DASHBOARD
#include "dashboard_config.hpp"
#endif
#include "mwd/service/bus_options.hpp"
#include "mwd/solver/solver_config.hpp"

namespace mwd {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigDir = fs::path(MWD_SOURCE_DIR) / "deploy" / "config";

// What the header claims: nothing (an example), or the defaults but the listed keys.
struct Claim {
  bool defaults = false;
  std::set<std::string> except;
};

Claim claim_of(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  Claim claim;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) {
    const auto at = line.find("mwd-config: defaults");
    if (at == std::string::npos) continue;
    claim.defaults = true;
    std::string rest = line.substr(at + std::string("mwd-config: defaults").size());
    rest = rest.substr(0, rest.find("  ("));
    const auto except = rest.find("except ");
    if (except == std::string::npos) break;
    std::istringstream keys(rest.substr(except + 7));
    std::string key;
    while (std::getline(keys, key, ',')) {
      key.erase(0, key.find_first_not_of(' '));
      key.erase(key.find_last_not_of(' ') + 1);
      claim.except.insert(key);
    }
  }
  return claim;
}

// The differences from the defaults, by key path, skipping the excepted keys.
class Differences {
 public:
  explicit Differences(std::set<std::string> except) : except_(std::move(except)) {}
  template <typename T>
  void check(const std::string& key, const T& read, const T& built_in) {
    checked_.insert(key);
    if (except_.count(key) == 0 && !(read == built_in)) differing_.push_back(key);
  }
  const std::vector<std::string>& differing() const { return differing_; }
  bool checked(const std::string& key) const { return checked_.count(key) > 0; }

 private:
  std::set<std::string> except_;
  std::set<std::string> checked_;
  std::vector<std::string> differing_;
};

void compare_bus(Differences& d, const transport::FastDdsBusConfig& read,
                 const transport::FastDdsBusConfig& built_in) {
  d.check("bus.domain_id", read.domain_id, built_in.domain_id);
  d.check("bus.qos_file", read.qos_file, built_in.qos_file);
  d.check("bus.participant_profile", read.participant_profile, built_in.participant_profile);
  d.check("bus.writer_profiles", read.writer_profiles, built_in.writer_profiles);
  d.check("bus.reader_profiles", read.reader_profiles, built_in.reader_profiles);
}

void compare_can(Differences& d, const can::CanLinkConfig& read,
                 const can::CanLinkConfig& built_in) {
  d.check("can.interface", read.interface, built_in.interface);
  d.check("can.nodes", read.nodes, built_in.nodes);
  d.check("can.send_timeout_ms", read.send_timeout_ms, built_in.send_timeout_ms);
  d.check("can.reorder_window", read.reorder_window, built_in.reorder_window);
  d.check("can.reconnect_interval_ms", read.reconnect_interval_ms, built_in.reconnect_interval_ms);
  d.check("can.kernel_filters", read.kernel_filters, built_in.kernel_filters);
}

void compare_line(Differences& d, const std::string& section, const serial::SerialPortConfig& read,
                  const serial::SerialPortConfig& built_in) {
  d.check(section + ".device", read.device, built_in.device);
  d.check(section + ".baud", read.baud, built_in.baud);
  d.check(section + ".data_bits", read.data_bits, built_in.data_bits);
  d.check(section + ".parity", read.parity, built_in.parity);
  d.check(section + ".stop_bits", read.stop_bits, built_in.stop_bits);
}

int item_number(const std::optional<wits::ItemId>& id) {
  return id ? id->record * 100 + id->item : 0;
}

core::Status compare_acquisition(const YAML::Node& root, const std::string& where, Differences& d) {
  acquisition::ServiceConfig read;
  if (auto st = acquisition::read_service_config(root, read, where); !st.ok()) return st;
  if (auto st = acquisition::validate_service_config(read, where); !st.ok()) return st;
  const acquisition::ServiceConfig built_in;
  d.check("log_level", read.log_level, built_in.log_level);
  d.check("source", read.source, built_in.source);
  d.check("scenario", read.scenario, built_in.scenario);
  d.check("rate_hz", read.rate_hz, built_in.rate_hz);
  d.check("tools", read.tools, built_in.tools);
  d.check("max_samples", read.max_samples, built_in.max_samples);
  d.check("health_interval_s", read.health_interval_s, built_in.health_interval_s);
  d.check("wait_for_readers_s", read.wait_for_readers_s, built_in.wait_for_readers_s);
  d.check("min_readers", read.min_readers, built_in.min_readers);
  d.check("output", read.output, built_in.output);
  compare_can(d, read.can, built_in.can);
  const acquisition::HardwareConfig& hw = read.hardware;
  const acquisition::HardwareConfig& hw0 = built_in.hardware;
  d.check("hardware.spi_device", hw.spi_device, hw0.spi_device);
  d.check("hardware.spi_speed_hz", hw.spi_speed_hz, hw0.spi_speed_hz);
  d.check("hardware.i2c_device", hw.i2c_device, hw0.i2c_device);
  d.check("hardware.i2c_address", hw.i2c_address, hw0.i2c_address);
  d.check("hardware.tool_id", hw.tool_id, hw0.tool_id);
  d.check("hardware.rate_hz", hw.rate_hz, hw0.rate_hz);
  d.check("hardware.gain", hw.gain, hw0.gain);
  return {};
}

core::Status compare_gateway(const YAML::Node& root, const std::string& where, Differences& d) {
  gateway::GatewayAppConfig read;
  if (auto st = gateway::read_gateway_config(root, read, where); !st.ok()) return st;
  if (auto st = gateway::check_gateway_config(read); !st.ok()) return st;
  const gateway::GatewayAppConfig built_in;
  d.check("log_level", read.log_level, built_in.log_level);
  d.check("health_interval_ms", read.health_interval, built_in.health_interval);
  const gateway::GatewayConfig& g = read.gateway;
  const gateway::GatewayConfig& g0 = built_in.gateway;
  compare_line(d, "serial", g.line, g0.line);
  d.check("serial.header", g.header, g0.header);
  d.check("serial.tool_id", g.tool_id, g0.tool_id);
  d.check("serial.min_interval_ms", g.min_interval, g0.min_interval);
  d.check("serial.reject_suspect", g.reject_suspect, g0.reject_suspect);
  d.check("serial.write_timeout_ms", g.write_timeout, g0.write_timeout);
  d.check("serial.max_age_ms", g.max_age, g0.max_age);
  d.check("log_store.path", read.log_store.path, built_in.log_store.path);
  d.check("log_store.batch_size", read.log_writer.batch_size, built_in.log_writer.batch_size);
  d.check("log_store.flush_interval_ms", read.log_writer.flush_interval,
          built_in.log_writer.flush_interval);
  d.check("log_store.max_backlog", read.log_writer.max_backlog, built_in.log_writer.max_backlog);
  const gateway::WitsConfig& w = read.wits;
  const gateway::WitsConfig& w0 = built_in.wits;
  d.check("wits.enabled", w.enabled, w0.enabled);
  compare_line(d, "wits", w.line, w0.line);
  d.check("wits.tcp_port", w.tcp_port, w0.tcp_port);
  d.check("wits.tcp_bind", w.tcp_bind, w0.tcp_bind);
  d.check("wits.decimals", w.decimals, w0.decimals);
  d.check("wits.live_interval_ms", w.live_interval, w0.live_interval);
  d.check("wits.heartbeat_interval_ms", w.heartbeat_interval, w0.heartbeat_interval);
  d.check("wits.well_id", w.well_id, w0.well_id);
  const std::vector<std::pair<const char*, std::optional<wits::ItemId> wits::ItemMap::*>> items{
      {"survey_measured_depth", &wits::ItemMap::survey_measured_depth},
      {"survey_vertical_depth", &wits::ItemMap::survey_vertical_depth},
      {"survey_inclination", &wits::ItemMap::survey_inclination},
      {"survey_azimuth", &wits::ItemMap::survey_azimuth},
      {"survey_magnetic_toolface", &wits::ItemMap::survey_magnetic_toolface},
      {"survey_gravity_toolface", &wits::ItemMap::survey_gravity_toolface},
      {"survey_north", &wits::ItemMap::survey_north},
      {"survey_east", &wits::ItemMap::survey_east},
      {"survey_dogleg_severity", &wits::ItemMap::survey_dogleg_severity},
      {"live_gravity_toolface", &wits::ItemMap::live_gravity_toolface},
      {"live_magnetic_toolface", &wits::ItemMap::live_magnetic_toolface},
      {"heartbeat", &wits::ItemMap::heartbeat}};
  for (const auto& [name, member] : items) {
    d.check(std::string("wits.items.") + name, item_number(w.items.*member),
            item_number(w0.items.*member));
  }
  const auto tie_on = [](const core::survey::TieOn& t) {
    return std::vector<double>{t.md, t.inc_deg, t.azi_deg, t.tvd, t.north, t.east};
  };
  d.check("wits.tie_on", tie_on(w.tie_on), tie_on(w0.tie_on));
  return {};
}

core::Status read_solver(const YAML::Node& root, const std::string& where) {
  solver::SolverServiceConfig read;
  if (auto st = solver::read_solver_config(root, read, kConfigDir.string(), where); !st.ok()) {
    return st;
  }
  return solver::validate_solver_config(read);
}

core::Status read_can_bridge(const YAML::Node& root, const std::string& where) {
  if (auto st = runtime::reject_unknown_keys(
          root, {"log_level", "bus", "can", "health_interval_ms"}, where);
      !st.ok()) {
    return st;
  }
  can::CanLinkConfig link;
  if (auto st = can::read_can_link_config(root["can"], link, where + ".can"); !st.ok()) {
    return st;
  }
  return can::make_node_map(link, {"tool-1"}).status();
}

#ifdef MWD_HAVE_DASHBOARD
core::Status read_dashboard(const YAML::Node& root, const std::string& where) {
  if (auto st = runtime::reject_unknown_keys(root, {"log_level", "bus", "dashboard"}, where);
      !st.ok()) {
    return st;
  }
  dashboard::DashboardConfig read;
  if (auto st = dashboard::read_dashboard_config(root["dashboard"], read, where + ": dashboard");
      !st.ok()) {
    return st;
  }
  return dashboard::validate_dashboard_config(read);
}
#endif

// The services whose defaults a file may claim, and those that only have examples.
using Comparison = std::function<core::Status(const YAML::Node&, const std::string&, Differences&)>;
const std::map<std::string, Comparison>& comparisons() {
  static const std::map<std::string, Comparison> kComparisons{
      {"acquisition.yaml", compare_acquisition}, {"gateway.yaml", compare_gateway}};
  return kComparisons;
}
const std::map<std::string, std::function<core::Status(const YAML::Node&, const std::string&)>>&
example_readers() {
  static const std::map<std::string,
                        std::function<core::Status(const YAML::Node&, const std::string&)>>
      kReaders{{"solver.yaml", read_solver},
               {"solver-standby.yaml", read_solver},
               {"can_bridge.yaml", read_can_bridge},
#ifdef MWD_HAVE_DASHBOARD
               {"dashboard.yaml", read_dashboard}
#endif
      };
  return kReaders;
}

std::vector<fs::path> config_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kConfigDir)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ExampleConfigsTest, every_file_is_read_by_its_service_and_the_bus_section_is_valid) {
  // GIVEN every file in deploy/config
  const std::vector<fs::path> files = config_files();
  ASSERT_GE(files.size(), 4u);
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    auto root = runtime::load_yaml_file(file.string());
    ASSERT_TRUE(root.ok()) << root.status().message();
    // THEN its service reads it without an error
    core::Status read;
    Differences ignored({});
    if (comparisons().count(name) > 0) {
      read = comparisons().at(name)(root.value(), name, ignored);
    } else {
      ASSERT_EQ(example_readers().count(name), 1u) << name << ": no service reads this file";
      read = example_readers().at(name)(root.value(), name);
    }
    EXPECT_TRUE(read.ok()) << name << ": " << read.message();
    if (root.value()["bus"]) {
      transport::FastDdsBusConfig bus;
      const core::Status bus_read = service::read_bus_config(root.value()["bus"], bus, name);
      EXPECT_TRUE(bus_read.ok()) << name << ": " << bus_read.message();
    }
  }
}

TEST(ExampleConfigsTest, a_file_that_claims_the_defaults_holds_exactly_the_defaults) {
  int claiming = 0;
  for (const fs::path& file : config_files()) {
    const std::string name = file.filename().string();
    const Claim claim = claim_of(file);
    if (!claim.defaults) continue;
    ++claiming;
    // GIVEN a file that claims the built-in defaults
    ASSERT_EQ(comparisons().count(name), 1u) << name << " claims defaults no test compares";
    auto root = runtime::load_yaml_file(file.string());
    ASSERT_TRUE(root.ok()) << root.status().message();
    // WHEN read into the service's config and compared with a default-constructed one
    Differences differences(claim.except);
    ASSERT_TRUE(comparisons().at(name)(root.value(), name, differences).ok());
    transport::FastDdsBusConfig bus;
    if (root.value()["bus"]) {
      ASSERT_TRUE(service::read_bus_config(root.value()["bus"], bus, name).ok());
    }
    compare_bus(differences, bus, transport::FastDdsBusConfig{});
    // THEN no value differs, and every excepted key is one the comparison knows
    EXPECT_TRUE(differences.differing().empty())
        << name
        << " differs from the defaults at: " << ::testing::PrintToString(differences.differing());
    for (const std::string& key : claim.except) {
      EXPECT_TRUE(differences.checked(key)) << name << ": 'except " << key << "' names no key";
    }
  }
  EXPECT_EQ(claiming, 2) << "acquisition.yaml and gateway.yaml claim the defaults";
}

TEST(ExampleConfigsTest, the_comparison_sees_a_value_that_is_not_the_default) {
  // GIVEN the acquisition defaults with one value changed
  const YAML::Node root = YAML::Load("min_readers: 2\nhardware: {gain: 3}\n");
  Differences differences({});
  ASSERT_TRUE(compare_acquisition(root, "test", differences).ok());
  // THEN both are reported, by key
  EXPECT_EQ(differences.differing(), (std::vector<std::string>{"min_readers", "hardware.gain"}));
}

}  // namespace
}  // namespace mwd
