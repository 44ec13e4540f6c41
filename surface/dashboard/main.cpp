// mwd-dashboard: the driller's display. Subscribes attitude, survey stations, rig depth and
// service health, serves the page and its WebSocket stream, and speaks Foxglove's WebSocket
// protocol for Foxglove or Lichtblick, all on one port.
#include <iostream>
#include <optional>
#include <string>

#include "bus_feed.hpp"
#include "dashboard_config.hpp"
#include "dashboard_server.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"

namespace {

constexpr const char* kService = "mwd-dashboard";
constexpr const char* kDescription = R"(The rig's live web dashboard: toolface dial, attitude,
survey stations, trajectory plots and service health in a browser at http://ADDR:PORT/, and
the rig topics over Foxglove's WebSocket protocol (ws://ADDR:PORT/foxglove). Flags override
the config file.)";

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::ServiceApp app{kService, kDescription};
  service::BusOptions bus_options{app};
  const auto fail = [&app](const std::string& message, int code = service::kExitUsage) {
    return app.fail(code, message);
  };
  std::string log_level = "info";
  std::optional<std::string> listen, north;
  std::optional<double> browser_rate_hz, stall_timeout_s, vs_azimuth_deg;
  std::optional<std::size_t> max_clients, client_buffer_bytes;
  CLI::App& cli = app.cli();
  cli.add_option("--listen", listen, "ADDRESS:PORT to serve on (default 127.0.0.1:8080)");
  cli.add_option("--north", north, "the azimuth shown: magnetic | true | grid (default true)");
  cli.add_option("--vs-azimuth-deg", vs_azimuth_deg, "vertical section azimuth");
  cli.add_option("--browser-rate-hz", browser_rate_hz, "page updates per second (default 10)");
  cli.add_option("--max-clients", max_clients, "connections served at once (default 64)");
  cli.add_option("--client-buffer-bytes", client_buffer_bytes,
                 "unsent bytes a client may hold before its queue drops the oldest");
  cli.add_option("--stall-timeout-s", stall_timeout_s,
                 "a client that reads nothing for this long is dropped (default 10)");
  if (auto code = app.parse(argc, argv)) return *code;

  // The file first, then the flags over it.
  dashboard::DashboardConfig config;
  const std::string& config_path = app.config_path();
  if (auto st = app.load_config([&](const YAML::Node& root) -> core::Status {
        for (core::Status s :
             {runtime::reject_unknown_keys(root, {"log_level", "bus", "dashboard"}, config_path),
              runtime::read_optional(root, "log_level", log_level, config_path)}) {
          if (!s.ok()) return s;
        }
        return dashboard::read_dashboard_config(root["dashboard"], config,
                                                config_path + ": dashboard");
      });
      !st.ok()) {
    return fail(st.message());
  }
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

  auto logger = app.make_logger(log_level);
  if (!logger.ok()) return fail(logger.status().message());
  const transport::FastDdsBusConfig& bus_config = bus_options.config();

  auto bus = transport::make_fastdds_bus(bus_config);
  if (!bus.ok()) {
    return fail("bus: " + bus.status().message(), service::exit_code_for_open(bus.status()));
  }
  {
    dashboard::DashboardServer server(config.server, config.model, dashboard::rig_channels(),
                                      *logger);
    if (auto s = server.start(); !s.ok()) return fail(s.message(), service::kExitUnavailable);
    transport::FastDdsBusConfig raw_bus = bus_config;
    raw_bus.participant_name = std::string(kService) + ".foxglove";
    auto feed = dashboard::BusFeed::start(**bus, raw_bus, server, *logger);
    if (!feed.ok()) return fail("bus: " + feed.status().message(), service::kExitUnavailable);
    // The launcher and the tests read this line for the URL (the port may have been 0).
    (*logger)->info("serving http://{}:{}/ on domain {}", config.server.address, server.port(),
                    bus_config.domain_id);
    std::cout << "mwd-dashboard: http://" << config.server.address << ":" << server.port() << "/"
              << std::endl;
    while (!app.shutdown().wait_for(std::chrono::milliseconds(500))) {
    }
    (*logger)->info("signal {}: stopping", app.shutdown().signal_number());
    feed.value().reset();
    server.stop();
  }
  return service::kExitOk;
}
