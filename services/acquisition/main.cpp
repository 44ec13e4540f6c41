// mwd-acquisition: reads the downhole tool's sensors (or simulates tools from a scenario) and
// publishes raw samples at a steady rate, with periodic service health.
#include <chrono>
#include <fstream>
#include <memory>

#include "mwd/acquisition/acquisition_service.hpp"
#include "mwd/acquisition/hardware_source.hpp"
#include "mwd/acquisition/service_config.hpp"
#include "mwd/acquisition/simulator_source.hpp"
#include "mwd/can/can_output_bus.hpp"
#include "mwd/can/socketcan_port.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/scenario/scenario.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"

int main(int argc, char** argv) {
  using namespace mwd;
  using service::kExitFailure;
  using service::kExitUnavailable;
  using service::kExitUsage;
  // First, before any thread starts.
  service::ServiceApp service_app{
      "mwd-acquisition",
      "Downhole acquisition: ADIS16209 + HMC5843 (or a simulated tool) to raw samples",
      {{kExitUnavailable, "the sensors, the CAN interface or the DDS bus"}}};
  service::BusOptions bus_options{service_app};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](int code, const std::string& message) {
    return service_app.fail(code, message);
  };
  std::string scenario_path, truth_csv, source, output, can_interface;
  double rate_hz = 0.0;
  std::uint64_t count = 0;
  double wait_for_readers_s = 0.0;
  int min_readers = 1;
  app.add_option("--source", source, "simulator | hardware (overrides the config)")
      ->check(CLI::IsMember({"simulator", "hardware"}));
  app.add_option("--output", output, "dds | can: where samples go (overrides the config)")
      ->check(CLI::IsMember({"dds", "can"}));
  app.add_option("--can-interface", can_interface, "SocketCAN interface for --output can");
  app.add_option("--scenario", scenario_path,
                 "simulator scenario YAML (default: the embedded demo scenario)");
  app.add_option("--rate-hz", rate_hz, "samples per second per tool")->check(CLI::PositiveNumber);
  app.add_option("--count", count, "publish N samples per tool, then exit (0: run until stopped)");
  app.add_option("--wait-for-readers-s", wait_for_readers_s,
                 "before the first sample, wait up to S s for a reader of the raw samples")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--min-readers", min_readers,
                 "with --wait-for-readers-s: wait for this many readers (e.g. solver and recorder)")
      ->check(CLI::PositiveNumber);
  app.add_option("--truth-csv", truth_csv,
                 "simulator: write tool,sequence,t_sample_ns,inc,az,tf of every sample");
  if (auto code = service_app.parse(argc, argv)) return *code;

  // The config file first, then the flags over it.
  acquisition::ServiceConfig config;
  if (core::Status st = service_app.load_config([&](const YAML::Node& root) {
        return acquisition::read_service_config(root, config, service_app.config_path());
      });
      !st.ok()) {
    return fail(kExitUsage, st.message());
  }
  if (!source.empty()) {
    bool known = false;
    config.source = acquisition::parse_source_kind(source, known);
  }
  if (!output.empty()) {
    bool known = false;
    config.output = acquisition::parse_output_kind(output, known);
  }
  if (!can_interface.empty()) config.can.interface = can_interface;
  if (!scenario_path.empty()) config.scenario = scenario_path;
  if (app.count("--rate-hz") > 0) config.rate_hz = rate_hz;
  if (app.count("--count") > 0) config.max_samples = count;
  if (app.count("--wait-for-readers-s") > 0) config.wait_for_readers_s = wait_for_readers_s;
  if (app.count("--min-readers") > 0) config.min_readers = min_readers;
  if (core::Status st = acquisition::validate_service_config(config, service_app.config_where());
      !st.ok()) {
    return fail(kExitUsage, st.message());
  }
  auto logger = service_app.make_logger(config.log_level);
  if (!logger.ok()) return fail(kExitUsage, logger.status().message());
  auto log = logger.value();

  // Sources before the bus: a missing device stops the service before DDS starts.
  std::vector<std::unique_ptr<acquisition::SampleSource>> sources;
  std::shared_ptr<const scenario::Scenario> scenario;
  double rate = 0.0;
  if (config.source == acquisition::SourceKind::kSimulator) {
    auto loaded = config.scenario.empty() ? scenario::load_embedded_demo_scenario()
                                          : scenario::load_scenario_file(config.scenario);
    if (!loaded.ok()) return fail(kExitUsage, loaded.status().message());
    scenario::Scenario s = std::move(loaded).value();
    if (config.rate_hz) s.rate_hz = *config.rate_hz;  // the truth follows the rate used
    rate = s.rate_hz;
    scenario = std::make_shared<const scenario::Scenario>(std::move(s));
    auto made =
        acquisition::make_simulator_sources(scenario, config.tools, runtime::wall_clock_ns());
    if (!made.ok()) return fail(kExitUsage, made.status().message());
    sources = std::move(made).value();
    log->info("simulator: scenario {} ({} tool(s))", scenario->origin, sources.size());
  } else {
    if (!truth_csv.empty()) return fail(kExitUsage, "--truth-csv needs the simulator source");
    acquisition::HardwareConfig hw = config.hardware;
    if (config.rate_hz) hw.rate_hz = *config.rate_hz;
    rate = hw.rate_hz;
    auto opened = acquisition::HardwareSource::open(hw);
    if (!opened.ok()) {
      return fail(service::exit_code_for_open(opened.status()), opened.status().message());
    }
    sources.push_back(std::move(opened).value());
    log->info("hardware: ADIS16209 on {}, HMC5843 on {} address 0x{:02X}, tool {}", hw.spi_device,
              hw.i2c_device, hw.i2c_address, hw.tool_id);
  }

  std::ofstream truth;
  if (!truth_csv.empty()) {
    truth.open(truth_csv, std::ios::trunc);
    if (!truth) return fail(kExitFailure, "cannot write truth CSV " + truth_csv);
    truth << acquisition::truth_csv_header();
  }

  // The bus: the rig's DDS domain, or the downhole CAN bus (no DDS participant at all).
  std::unique_ptr<transport::MessageBus> bus;
  std::unique_ptr<can::SocketCanPort> can_port;
  if (config.output == acquisition::OutputKind::kCan) {
    std::vector<std::string> tool_ids;
    for (const auto& s : sources) tool_ids.push_back(s->tool_id());
    auto nodes = can::make_node_map(config.can, tool_ids);
    if (!nodes.ok()) return fail(kExitUsage, nodes.status().message());
    for (const std::string& tool : tool_ids) {
      if (!nodes.value().node_of(tool)) {
        return fail(kExitUsage, "tool " + tool + " has no node id in can.nodes");
      }
    }
    can::SocketCanOptions port_options;
    port_options.interface = config.can.interface;
    port_options.receive_error_frames = true;  // the controller's state: bus-off, passive
    port_options.receive_data_frames = false;  // no other node's frames
    port_options.send_timeout = std::chrono::milliseconds(config.can.send_timeout_ms);
    auto port = can::SocketCanPort::open(port_options);
    if (!port.ok())
      return fail(service::exit_code_for_open(port.status()), port.status().message());
    can_port = std::move(port).value();
    bus = std::make_unique<can::CanOutputBus>(*can_port, nodes.value(), log);
    log->info("output: CAN interface {}", config.can.interface);
  } else {
    auto dds = transport::make_fastdds_bus(bus_options.config());
    if (!dds.ok()) return fail(service::exit_code_for_open(dds.status()), dds.status().message());
    bus = std::move(dds).value();
  }

  acquisition::AcquisitionConfig service_config;
  service_config.rate_hz = rate;
  service_config.max_samples = config.max_samples;
  service_config.health_interval_s = config.health_interval_s;
  service_config.wait_for_readers_s = config.wait_for_readers_s;
  service_config.min_readers = config.min_readers;
  acquisition::SteadyPacingClock clock;
  acquisition::AcquisitionService service(service_config, *bus, std::move(sources), clock, log);
  if (truth.is_open()) {
    service.set_sample_observer([&](std::size_t, const transport::RawSampleMsg& sample) {
      truth << acquisition::truth_csv_row(*scenario, sample);
    });
  }
  // The signals are blocked; polling takes a pending one (the service asks every <= 100 ms).
  core::Status ran =
      service.run([&] { return service_app.shutdown().wait_for(std::chrono::milliseconds(0)); });
  if (!ran.ok()) return fail(kExitFailure, ran.message());
  if (truth.is_open()) {
    truth.flush();
    if (!truth) return fail(kExitFailure, "writing truth CSV " + truth_csv + " failed");
  }
  if (service_app.shutdown().signal_number() != 0)
    log->info("stopped by signal {}", service_app.shutdown().signal_number());
  return service::kExitOk;
}
