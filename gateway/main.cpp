// mwd-gateway: attitude from the bus to the legacy 7-byte serial line and to the log store.
#include <memory>
#include <optional>
#include <string>

#include "mwd/gateway/gateway_config.hpp"
#include "mwd/gateway/gateway_service.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/log_store/log_writer.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/serial/serial_config.hpp"
#include "mwd/serial/serial_flags.hpp"
#include "mwd/serial/serial_port.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"

namespace {

constexpr const char* kDescription = R"(The gateway: subscribes attitude; writes the newest valid
attitude of one tool (serial.tool_id) as legacy 7-byte frames on a serial line, paced to the
line (one frame per frame time, or min_interval_ms), never a backlog and never a repeat; logs
every attitude of every tool to the SQLite log store; publishes its counters on the health
topic. Flags override the config file.)";

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::ServiceApp service_app{
      "mwd-gateway",
      kDescription,
      {{service::kExitUnavailable, "the serial device, the WITS output or the log store"}}};
  service::BusOptions bus_options{service_app};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](const std::string& message, int code = service::kExitUsage) {
    return service_app.fail(code, message);
  };
  std::optional<std::string> header, tool_id, log_store_path;
  std::optional<long long> min_interval_ms, health_interval_ms, max_age_ms, log_max_backlog;
  serial::SerialLineFlags line_flags;
  serial::add_serial_line_flags(app, line_flags);
  app.add_option("--header", header, "frame header byte, e.g. 0xFF (serial.header)");
  app.add_option("--tool-id", tool_id,
                 "the one tool the line carries (serial.tool_id; default tool-1)");
  app.add_option("--min-interval-ms", min_interval_ms,
                 "at most one frame per this interval, if longer than the frame time")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-age-ms", max_age_ms,
                 "attitudes older than this on arrival are logged, not framed (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-store", log_store_path, "SQLite log store file (log_store.path)");
  app.add_option("--log-max-backlog", log_max_backlog,
                 "attitudes held while the log store fails; beyond, the oldest are shed "
                 "(log_store.max_backlog; default 1000000)")
      ->check(CLI::PositiveNumber);
  std::optional<std::string> wits_device;
  std::optional<int> wits_tcp_port;
  app.add_option("--wits-device", wits_device,
                 "WITS level 0 on this second serial device (wits.device; enables wits)");
  app.add_option("--wits-tcp-port", wits_tcp_port,
                 "WITS level 0 on this TCP port, 0 any free one (wits.tcp_port; enables wits)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--health-interval-ms", health_interval_ms, "health topic period")
      ->check(CLI::PositiveNumber);
  if (auto code = service_app.parse(argc, argv)) return *code;

  // The file first, then the flags over it.
  gateway::GatewayAppConfig config;
  transport::FastDdsBusConfig& bus_config = bus_options.config();
  const std::string& config_path = service_app.config_path();
  if (auto s = service_app.load_config([&](const YAML::Node& root) -> core::Status {
        if (auto st = gateway::read_gateway_config(root, config, config_path); !st.ok()) return st;
        // A relative log store path in the file is relative to the file.
        const std::string& path = config.log_store.path;
        if (!path.empty() && path.front() != '/') {
          config.log_store.path = runtime::directory_of(config_path) + "/" + path;
        }
        return {};
      });
      !s.ok()) {
    return fail(s.message());
  }
  serial::SerialPortConfig& line = config.gateway.line;
  if (auto s = serial::apply_serial_line_flags(line_flags, line); !s.ok()) {
    return fail(s.message());
  }
  if (header) {
    auto parsed = serial::parse_header_byte(*header);
    if (!parsed.ok()) return fail("--header: " + parsed.status().message());
    if (!core::is_valid_legacy_header(*parsed)) {
      return fail("--header: " + serial::header_byte_text(*parsed) +
                  " is a valid BCD byte; a legacy header needs a nibble above 9");
    }
    config.gateway.header = *parsed;
  }
  if (tool_id) config.gateway.tool_id = *tool_id;
  if (min_interval_ms) config.gateway.min_interval = std::chrono::milliseconds{*min_interval_ms};
  if (max_age_ms) config.gateway.max_age = std::chrono::milliseconds{*max_age_ms};
  if (log_store_path) config.log_store.path = *log_store_path;
  if (log_max_backlog) config.log_writer.max_backlog = static_cast<std::size_t>(*log_max_backlog);
  if (wits_device) {
    config.wits.enabled = true;
    config.wits.line.device = *wits_device;
  }
  if (wits_tcp_port) {
    config.wits.enabled = true;
    config.wits.tcp_port = *wits_tcp_port;
  }
  if (health_interval_ms) config.health_interval = std::chrono::milliseconds{*health_interval_ms};
  if (auto s = gateway::check_gateway_config(config); !s.ok()) return fail(s.message());

  auto logger = service_app.make_logger(config.log_level);
  if (!logger.ok()) return fail(logger.status().message());

  // The line first: a missing or wrong device is the likeliest start-up fault, and it should
  // not wait for DDS discovery to be reported.
  {
    auto probe = serial::SerialPort::open(line);
    if (!probe.ok()) {
      return fail(probe.status().message(), service::exit_code_for_open(probe.status()));
    }
  }
  auto store = log_store::LogStore::open(config.log_store);
  std::unique_ptr<log_store::LogWriter> writer;
  if (store.ok()) {
    writer = std::make_unique<log_store::LogWriter>(std::move(store).value(), config.log_writer,
                                                    *logger);
  } else if (log_store::file_system_full(config.log_store.path)) {
    // A full disk is no reason to leave the line dark: frame, hold the backlog, open later.
    (*logger)->error(
        "log store: {}: its file system is full; framing the line, holding up to {} attitudes "
        "and opening the store when there is space",
        store.status().message(), config.log_writer.max_backlog);
    writer = std::make_unique<log_store::LogWriter>(
        [store_config = config.log_store] { return log_store::LogStore::open(store_config); },
        config.log_store.path, config.log_writer, *logger);
  } else {
    return fail("log store: " + store.status().message(), service::kExitUnavailable);
  }
  log_store::LogWriter& log_writer = *writer;

  auto bus = transport::make_fastdds_bus(bus_config);
  if (!bus.ok()) {
    return fail("bus: " + bus.status().message(), service::exit_code_for_open(bus.status()));
  }
  // WITS level 0 on a second serial device or a TCP port, when enabled.
  std::unique_ptr<gateway::WitsOutput> wits;
  if (config.wits.enabled) {
    std::unique_ptr<gateway::WitsSink> sink;
    if (!config.wits.line.device.empty()) {
      auto serial_sink = gateway::SerialWitsSink::open(config.wits.line);
      if (!serial_sink.ok()) {
        return fail(serial_sink.status().message(),
                    service::exit_code_for_open(serial_sink.status()));
      }
      sink = std::move(serial_sink).value();
    } else {
      auto server = gateway::TcpWitsServer::open(config.wits.tcp_bind,
                                                 static_cast<std::uint16_t>(config.wits.tcp_port));
      if (!server.ok()) {
        return fail(server.status().message(), service::exit_code_for_open(server.status()));
      }
      sink = std::move(server).value();
    }
    (*logger)->info("WITS level 0 on {}", sink->describe());
    wits = std::make_unique<gateway::WitsOutput>(config.wits, config.gateway.tool_id,
                                                 std::move(sink), *logger);
    // The trajectory of a new station needs the tool's earlier ones: the log store's (edits
    // included: an excluded survey is left out), once the writer has caught up.
    wits->set_station_history([&log_writer, path = config.log_store.path](const std::string& tool)
                                  -> core::Result<std::vector<transport::SurveyStationMsg>> {
      (void)log_writer.flush_for(std::chrono::seconds(2));
      log_store::LogStoreConfig read_config;
      read_config.path = path;
      read_config.read_only = true;
      auto reader = log_store::LogStore::open(read_config);
      if (!reader.ok()) return reader.status();
      log_store::LogStore::Query query;
      query.tool_id = tool;
      auto rows = reader.value()->query_survey_stations(query);
      if (!rows.ok()) return rows.status();
      std::vector<transport::SurveyStationMsg> stations;
      for (const auto& row : rows.value()) {
        if (!row.excluded) stations.push_back(row.station);
      }
      return stations;
    });
    wits->start();
  }
  {
    gateway::GatewayService service(**bus, log_writer, config.gateway, *logger);
    service.set_wits_output(wits.get());
    if (auto s = service.start(); !s.ok()) return fail(s.message(), service::kExitUnavailable);
    (*logger)->info("running on domain {}, log store {}", bus_config.domain_id,
                    config.log_store.path);
    while (!service_app.shutdown().wait_for(config.health_interval)) {
      if (auto s = service.publish_health(); !s.ok()) {
        (*logger)->warn("health: {}", s.message());
      }
    }
    (*logger)->info("signal {}: stopping", service_app.shutdown().signal_number());
    service.stop();
    (void)service.publish_health();
    (*logger)->info("at shutdown: {} {}", service.stats_text(), service.gaps_text());
  }
  if (wits) {
    wits->stop();
    const gateway::WitsStats w = wits->stats();
    (*logger)->info("WITS: {} survey, {} live, {} heartbeat records sent, {} failed",
                    w.survey_records, w.live_records, w.heartbeats, w.send_failures);
  }
  log_writer.flush();
  (*logger)->info("log store: {} attitudes written", log_writer.stats().written);
  return service::kExitOk;
}
