// mwd-can-bridge: reads the downhole CAN bus (SocketCAN) and publishes every reassembled raw
// sample on the rig's DDS raw-sample topic, with its counters on the health topic.
#include <cmath>
#include <string>
#include <vector>

#include "mwd/can/can_link_config.hpp"
#include "mwd/can/socketcan_port.hpp"
#include "mwd/can_bridge/can_bridge.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"

int main(int argc, char** argv) {
  using namespace mwd;
  using service::kExitUnavailable;
  using service::kExitUsage;
  // First, before any thread starts.
  service::ServiceApp service_app{
      "mwd-can-bridge",
      "CAN-to-DDS bridge: raw samples from a SocketCAN interface to the rig's bus"};
  service::BusOptions bus_options{service_app};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](int code, const std::string& message) {
    return service_app.fail(code, message);
  };
  std::string interface;
  std::vector<std::string> tools, node_flags;
  int health_interval_ms = 0;
  double wait_for_readers_s = 0.0;
  app.add_option("--interface", interface, "SocketCAN interface (default vcan0)");
  app.add_option("--tool", tools,
                 "read this tool, node id from its name tool-<n> (repeatable; default tool-1)");
  app.add_option("--node", node_flags, "TOOL=NODE: read TOOL at node id NODE (repeatable)");
  app.add_option("--health-interval-ms", health_interval_ms, "health topic period")
      ->check(CLI::PositiveNumber);
  app.add_option("--wait-for-readers-s", wait_for_readers_s,
                 "before reading the bus, wait up to S s for a reader of the raw samples")
      ->check(CLI::NonNegativeNumber);
  if (auto code = service_app.parse(argc, argv)) return *code;

  // The config file first, then the flags over it.
  const std::string& config_path = service_app.config_path();
  can::CanLinkConfig link;
  std::string level = "info";
  int health_ms = 5000;
  const auto read_bridge = [&](const YAML::Node& r) -> core::Status {
    if (!r || r.IsNull()) return {};
    if (!r.IsMap()) {
      return {core::StatusCode::kInvalidArgument, config_path + ": a config file is a map of keys"};
    }
    for (core::Status st : {runtime::reject_unknown_keys(
                                r, {"log_level", "bus", "can", "health_interval_ms"}, config_path),
                            runtime::read_optional(r, "log_level", level, config_path),
                            runtime::read_optional(r, "health_interval_ms", health_ms, config_path),
                            can::read_can_link_config(r["can"], link, config_path + ".can")}) {
      if (!st.ok()) return st;
    }
    return {};
  };
  if (core::Status st = service_app.load_config(read_bridge); !st.ok()) {
    return fail(kExitUsage, st.message());
  }
  if (!interface.empty()) link.interface = interface;
  if (app.count("--health-interval-ms") > 0) health_ms = health_interval_ms;
  if (health_ms <= 0) return fail(kExitUsage, "health_interval_ms must be > 0");
  if (!node_flags.empty()) {
    link.nodes.clear();
    for (const std::string& text : node_flags) {
      auto pair = can::parse_node_assignment(text);
      if (!pair.ok()) return fail(kExitUsage, pair.status().message());
      link.nodes.push_back(pair.value());
    }
  }
  if (tools.empty()) tools.push_back("tool-1");
  auto nodes = can::make_node_map(link, tools);
  if (!nodes.ok()) return fail(kExitUsage, nodes.status().message());

  auto logger = service_app.make_logger(level);
  if (!logger.ok()) return fail(kExitUsage, logger.status().message());
  auto log = logger.value();

  auto bus = transport::make_fastdds_bus(bus_options.config());
  if (!bus.ok()) return fail(service::exit_code_for_open(bus.status()), bus.status().message());
  auto sample_writer = bus.value()->writer<transport::RawSampleMsg>();
  if (!sample_writer.ok()) return fail(kExitUnavailable, sample_writer.status().message());
  auto health_writer = bus.value()->writer<transport::ServiceHealthMsg>();
  if (!health_writer.ok()) return fail(kExitUnavailable, health_writer.status().message());

  can::SocketCanOptions port_options;
  port_options.interface = link.interface;
  port_options.receive_error_frames = true;
  port_options.send_timeout = std::chrono::milliseconds(link.send_timeout_ms);
  if (link.kernel_filters) port_options.filters = can::filters_for_nodes(nodes.value().node_ids());
  // The port is (re)opened only when the interface is up, so a down interface is reported as
  // down rather than as a bound socket that never receives.
  can_bridge::PortOpener open_port =
      [port_options]() -> core::Result<std::unique_ptr<can::FramePort>> {
    auto up = can::interface_is_up(port_options.interface);
    if (!up.ok()) return up.status();
    if (!up.value()) {
      return core::Status{core::StatusCode::kIoError,
                          "CAN interface " + port_options.interface + " is down"};
    }
    auto port = can::SocketCanPort::open(port_options);
    if (!port.ok()) return port.status();
    return std::unique_ptr<can::FramePort>(std::move(port).value());
  };

  can_bridge::BridgeConfig config;
  config.nodes = nodes.value();
  config.reorder_window = link.reorder_window;
  config.reconnect_interval = std::chrono::milliseconds(link.reconnect_interval_ms);
  config.health_interval = std::chrono::milliseconds(health_ms);
  auto bridge = can_bridge::CanBridge::create(config, open_port, *sample_writer.value(),
                                              health_writer.value().get(), log);
  if (!bridge.ok()) return fail(kExitUsage, bridge.status().message());

  std::string node_list;
  for (std::uint8_t node : config.nodes.node_ids()) {
    node_list +=
        (node_list.empty() ? "" : ", ") + *config.nodes.tool_of(node) + "=" + std::to_string(node);
  }
  // A sample published before any reader matched is lost (the topic is volatile): a rig
  // started all at once waits, and the frames meanwhile stay with the other nodes.
  if (wait_for_readers_s > 0.0) {
    const auto give_up = std::chrono::steady_clock::now() +
                         std::chrono::milliseconds(std::llround(wait_for_readers_s * 1000.0));
    while (sample_writer.value()->matched_readers() == 0 &&
           std::chrono::steady_clock::now() < give_up &&
           !service_app.shutdown().wait_for(std::chrono::milliseconds(10))) {
    }
    if (sample_writer.value()->matched_readers() == 0) {
      log->warn("no reader of the raw samples after {} s: reading the bus anyway",
                wait_for_readers_s);
    }
  }
  log->info("reading {} for {} (kernel filters {})", link.interface, node_list,
            link.kernel_filters ? "on" : "off");
  bridge.value()->run(
      [&] { return service_app.shutdown().wait_for(std::chrono::milliseconds(0)); });
  if (!sample_writer.value()->wait_for_acknowledgments(std::chrono::seconds(5))) {
    log->warn("the last samples were not acknowledged by every reader within 5 s");
  }
  if (service_app.shutdown().signal_number() != 0)
    log->info("stopped by signal {}", service_app.shutdown().signal_number());
  return service::kExitOk;
}
