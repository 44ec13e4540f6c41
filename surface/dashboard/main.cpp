// mwd-dashboard: the driller's display. Subscribes attitude, survey stations, rig depth and
// service health, serves the page and its WebSocket stream, and speaks Foxglove's WebSocket
// protocol for Foxglove or Lichtblick, all on one port.
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "bus_feed.hpp"
#include "dashboard_config.hpp"
#include "dashboard_server.hpp"
#include "mwd/runtime/logging.hpp"
#include "mwd/runtime/shutdown.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace {

constexpr const char* kService = "mwd-dashboard";
constexpr const char* kDescription = R"(The rig's live web dashboard: toolface dial, attitude,
survey stations, trajectory plots and service health in a browser at http://ADDR:PORT/, and
the rig topics over Foxglove's WebSocket protocol (ws://ADDR:PORT/foxglove). Flags override
the config file.)";

int fail(const std::string& message) {
  std::cerr << kService << ": " << message << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  runtime::ShutdownSignal shutdown;

  CLI::App app{kDescription, kService};
  app.set_version_flag("--version", std::string(kService) + " " + MWD_VERSION);
  std::string config_path, log_level = "info";
  std::optional<std::string> listen, north;
  std::optional<double> browser_rate_hz, stall_timeout_s, vs_azimuth_deg;
  std::optional<std::size_t> max_clients, client_buffer_bytes;
  transport::FastDdsBusConfig bus_flags;
  app.add_option("--config", config_path, "YAML config file")->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off");
  app.add_option("--listen", listen, "ADDRESS:PORT to serve on (default 127.0.0.1:8080)");
  app.add_option("--north", north, "the azimuth shown: magnetic | true | grid (default true)");
  app.add_option("--vs-azimuth-deg", vs_azimuth_deg, "vertical section azimuth");
  app.add_option("--browser-rate-hz", browser_rate_hz, "page updates per second (default 10)");
  app.add_option("--max-clients", max_clients, "connections served at once (default 64)");
  app.add_option("--client-buffer-bytes", client_buffer_bytes,
                 "unsent bytes a client may hold before its queue drops the oldest");
  app.add_option("--stall-timeout-s", stall_timeout_s,
                 "a client that reads nothing for this long is dropped (default 10)");
  transport::add_bus_options(app, bus_flags);
  CLI11_PARSE(app, argc, argv);

  dashboard::DashboardConfig config;
  transport::FastDdsBusConfig bus_config;
  const auto read_dashboard = [&](const YAML::Node& root) -> core::Status {
    if (!root || root.IsNull()) return {};
    for (core::Status st :
         {runtime::reject_unknown_keys(root, {"log_level", "bus", "dashboard"}, config_path),
          runtime::read_optional(root, "log_level", log_level, config_path)}) {
      if (!st.ok()) return st;
    }
    return dashboard::read_dashboard_config(root["dashboard"], config, config_path + ": dashboard");
  };
  if (auto st = transport::load_service_config(config_path, read_dashboard, app, bus_flags,
                                               kService, bus_config);
      !st.ok()) {
    return fail(st.message());
  }
  if (app.count("--log-level") > 0) log_level = app["--log-level"]->as<std::string>();
  if (listen) {
    if (auto st = dashboard::parse_listen(*listen, config.server); !st.ok()) {
      return fail("--" + st.message());
    }
  }
  if (north) {
    auto kind = core::survey::parse_north_kind(*north);
    if (!kind.ok()) return fail("--north: " + kind.status().message());
    config.model.north = *kind;
  }
  if (vs_azimuth_deg) config.model.vs_azimuth_deg = *vs_azimuth_deg;
  if (browser_rate_hz) config.server.browser_rate_hz = *browser_rate_hz;
  if (max_clients) config.server.max_clients = *max_clients;
  if (client_buffer_bytes) config.server.socket_buffer_bytes = *client_buffer_bytes;
  if (stall_timeout_s) config.server.stall_timeout_s = *stall_timeout_s;
  if (auto st = dashboard::validate_dashboard_config(config); !st.ok()) return fail(st.message());

  auto logger = runtime::make_service_logger(kService, log_level);
  if (!logger.ok()) return fail(logger.status().message());
  bus_config.logger = *logger;

  auto bus = transport::make_fastdds_bus(bus_config);
  if (!bus.ok()) return fail("bus: " + bus.status().message());
  {
    dashboard::DashboardServer server(config.server, config.model, dashboard::rig_channels(),
                                      *logger);
    if (auto s = server.start(); !s.ok()) return fail(s.message());
    transport::FastDdsBusConfig raw_bus = bus_config;
    raw_bus.participant_name = std::string(kService) + ".foxglove";
    auto feed = dashboard::BusFeed::start(**bus, raw_bus, server);
    if (!feed.ok()) return fail("bus: " + feed.status().message());
    // The launcher and the tests read this line for the URL (the port may have been 0).
    (*logger)->info("serving http://{}:{}/ on domain {}", config.server.address, server.port(),
                    bus_config.domain_id);
    std::cout << "mwd-dashboard: http://" << config.server.address << ":" << server.port() << "/"
              << std::endl;
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    (*logger)->info("signal {}: stopping", shutdown.signal_number());
    feed.value().reset();
    server.stop();
  }
  return 0;
}
